#include "mfv/verify/checks/moments.hpp"

#include "common.hpp"
#include "degree_tally.hpp"

#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace mfv::verify {

namespace {

using namespace detail;

/// The effective weights of a scheme at one particle, probed through evaluate_fields().
struct ProbedWeights {
  bool ok = true;                         ///< every probe evaluated (status ok, cond below cond_max)
  std::vector<std::vector<Real>> phi;     ///< [output][stencil entry]
  std::vector<std::vector<Real>> prior;   ///< [output][axis]: the weights of the prior gradient
  Real cond = 0;                          ///< the largest condition number of the probes
};

/// The probes: field k is 1 at stencil entry k and 0 elsewhere, with zero prior gradient; they
/// go in one evaluate_fields() call per thread on contiguous ranges of k, so that a built-in
/// scheme builds its systems once per range (the same bits as one call per probe). Schemes that
/// read a prior gradient get Dim more probes: field 0, prior gradient e_a.
template <int Dim>
ProbedWeights probe_weights(const Scheme<Dim, Real>& scheme, const Stencil<Dim, Real>& st) {
  const std::size_t m = st.size(), n_out = scheme.outputs().size();
  const Real cond_max = default_cond_max<Real>();
  ProbedWeights pw;
  pw.phi.assign(n_out, std::vector<Real>(m));
  pw.prior.assign(n_out, std::vector<Real>(Dim, Real(0)));
  std::vector<Real> conds(m);
  bool ok = true;
  ExceptionCollector errors;
#pragma omp parallel
  {
    const auto n_threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t begin = m * thread / n_threads, end = m * (thread + 1) / n_threads, n_probes = end - begin;
    errors.run(static_cast<long>(begin), [&] {
      if (n_probes == 0) return;
      std::vector<Real> values(n_probes * m, Real(0)), got(n_probes * n_out);
      for (std::size_t f = 0; f < n_probes; ++f) values[f * m + begin + f] = 1;
      const std::vector<Vec<Dim, Real>> priors(n_probes, Vec<Dim, Real>::Zero());
      std::vector<Diagnostics<Real>> diag(n_probes);
      scheme.evaluate_fields(st, n_probes, values, priors, got, diag);
      for (std::size_t f = 0; f < n_probes; ++f) {
        const std::size_t k = begin + f;
        const auto& d = diag[f];
        if (classify(d.status == SolveStatus::singular, d.cond, cond_max) != SolveStatus::ok || d.status != SolveStatus::ok) {
#pragma omp atomic write
          ok = false;
        }
        conds[k] = d.cond;
        for (std::size_t o = 0; o < n_out; ++o) pw.phi[o][k] = got[f * n_out + o];
      }
    });
  }
  errors.rethrow();
  pw.ok = ok;
  if (!ok) return pw;
  pw.cond = *std::max_element(conds.begin(), conds.end());
  if (scheme.needs_prior_gradient()) {
    const std::vector<Real> values(static_cast<std::size_t>(Dim) * m, Real(0));
    std::vector<Vec<Dim, Real>> priors(Dim, Vec<Dim, Real>::Zero());
    for (int a = 0; a < Dim; ++a) priors[static_cast<std::size_t>(a)][a] = 1;
    std::vector<Real> got(static_cast<std::size_t>(Dim) * n_out);
    std::vector<Diagnostics<Real>> diag(Dim);
    scheme.evaluate_fields(st, Dim, values, priors, got, diag);
    for (int a = 0; a < Dim; ++a)
      for (std::size_t o = 0; o < n_out; ++o) pw.prior[o][static_cast<std::size_t>(a)] = got[static_cast<std::size_t>(a) * n_out + o];
  }
  return pw;
}

/// The moment conditions sum_k phi_k^a m_b(r_k) (+ prior . grad m_b(0)) = delta_ab of probed
/// weights, for every b of the basis and output a: per side for piecewise schemes, over the whole
/// stencil otherwise. Each failure lowers the output's first failing degree in oc.
template <int Dim>
void check_moment_conditions(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims, const Tolerance& tol,
                             const std::vector<MultiIndex<Dim>>& basis, Index i, const Stencil<Dim, Real>& st,
                             const ProbedWeights& pw, Outcome& oc) {
  const auto outputs = scheme.outputs();
  const Real eps = static_cast<Real>(scheme_epsilon(scheme.name()));
  const std::size_t m = st.size();
  constexpr int everywhere = std::numeric_limits<int>::min();
  std::vector<int> sides;
  if (claims.piecewise) {
    for (std::size_t k = 0; k < m; ++k) {
      const int sd = s.particles.sides[st.j[k]];
      if (std::find(sides.begin(), sides.end(), sd) == sides.end()) sides.push_back(sd);
    }
  } else {
    sides.push_back(everywhere);
  }
  std::vector<std::vector<Real>> monomials(basis.size(), std::vector<Real>(m));  // m_b(r_k), once for every side
  for (std::size_t b = 0; b < basis.size(); ++b)
    for (std::size_t k = 0; k < m; ++k) monomials[b][k] = taylor_monomial<Dim, Real>(basis[b], Vec<Dim, Real>(st.rho[k] * st.h));
  for (const int side : sides) {
    const bool own = side == everywhere || side == st.side_i;
    for (std::size_t b = 0; b < basis.size(); ++b) {
      const int p = degree<Dim>(basis[b]);
      const std::vector<Real>& mono_b = monomials[b];
      for (std::size_t o = 0; o < outputs.size(); ++o) {
        if (p >= oc.first_failure[o]) continue;
        // Round-off scale: every weight carries an error of order cond eps max_k |phi_k|, so the
        // sum's error is bounded by cond eps (sum_k |phi_k|) max_k |m_b(r_k)|.
        Real sum = 0, weight_sum = 0, biggest = 0;
        for (std::size_t k = 0; k < m; ++k) {
          if (side != everywhere && s.particles.sides[st.j[k]] != side) continue;
          const Real mono = mono_b[k];
          sum += pw.phi[o][k] * mono;
          weight_sum += std::fabs(pw.phi[o][k]);
          biggest = std::max(biggest, std::fabs(mono));
        }
        Real mag = weight_sum * biggest;
        if (own && p == 1) {
          int axis = 0;
          while (basis[b][static_cast<std::size_t>(axis)] == 0) ++axis;
          sum += pw.prior[o][static_cast<std::size_t>(axis)];
          // The prior weights of an output come out of one solve together (B^-1 times a sum), so
          // each carries an error of order cond eps times the largest of them, also the ones
          // that are exactly zero in exact arithmetic (a particle alone on its side, where the
          // prior weights are B^-1 B = I up to round-off).
          Real row = 0;
          for (int a = 0; a < Dim; ++a) row = std::max(row, std::fabs(pw.prior[o][static_cast<std::size_t>(a)]));
          mag += row;
        }
        const Real expected = own ? monomial_output<Dim>(outputs[o], basis[b], Vec<Dim, Real>::Zero()) : Real(0);
        const Real allowed = tolerance(tol, eps, pw.cond, expected, mag);
        const Real err = std::fabs(sum - expected);
        if (p <= claims.degree[o]) oc.worst_ratio[o] = std::max(oc.worst_ratio[o], ratio_of(err, allowed));
        if (err <= allowed) continue;
        oc.first_failure[o] = p;
        oc.example[o] = fmt::format("particle {}: sum_j phi_j^{} m_{}(r_ij){} = {}, expected {} (tolerance {})", i,
                                    outputs[o].name, derivative_name<Dim>(basis[b]),
                                    side == everywhere ? "" : " over side " + std::to_string(side), format_significant(sum, 10),
                                    format_significant(expected, 3), format_significant(allowed, 3));
      }
    }
  }
}

/// Probes the scheme at particle i and checks the moment conditions of the probed weights.
template <int Dim>
Outcome moment_outcome(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims, const Tolerance& tol,
                       const std::vector<MultiIndex<Dim>>& basis, Index i) {
  Outcome oc(scheme.outputs().size());
  Stencil<Dim, Real> st;
  build_stencil(s.particles, s.neighbors, s.kernel, s.smoothing, i, scheme.kernel_order(), st);
  const auto pw = probe_weights<Dim>(scheme, st);
  if (!pw.ok) return oc;
  oc.evaluated = true;
  check_moment_conditions<Dim>(s, scheme, claims, tol, basis, i, st, pw, oc);
  return oc;
}

/// An in-process scheme seen through the stencil interface, for the probes: each field of
/// evaluate_fields() is one call of the scheme on the stencil's particles (the particle and its
/// neighbours, with their volumes, sides, kinds and h), read at the particle. Where a call on
/// those alone fails (a neighbour with too few neighbours of its own to solve for, as in scatter
/// mode), that particle's remaining probes are calls on the whole case, the field zero off the
/// stencil. A probe's prior gradient is given at every particle of the call (uniform), which for
/// the built-ins' contract (Weights::prior: the prior at the particle itself) is the same probe.
template <int Dim>
class StencilCalls final : public Scheme<Dim, Real> {
 public:
  StencilCalls(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext)
      : s_(s), scheme_(scheme), ext_(ext), names_(output_names<Dim>(scheme.outputs())) {}
  std::string name() const override { return scheme_.name(); }
  std::vector<Output<Dim>> outputs() const override { return scheme_.outputs(); }
  int claimed_degree(const Output<Dim>& a) const override { return scheme_.claimed_degree(a); }
  bool piecewise_by_side() const override { return scheme_.piecewise_by_side(); }
  int kernel_order() const override { return scheme_.kernel_order(); }
  bool needs_prior_gradient() const override { return scheme_.needs_prior_gradient(); }
  Diagnostics<Real> evaluate(const SchemeInput<Dim, Real>&, std::span<Real>) const override { throw refused(); }
  Diagnostics<Real> weights(const Stencil<Dim, Real>&, Weights<Dim, Real>&) const override { throw refused(); }

  void evaluate_fields(const Stencil<Dim, Real>& st, std::size_t n_fields, std::span<const Real> values,
                       std::span<const Vec<Dim, Real>> priors, std::span<Real> out, std::span<Diagnostics<Real>> diag) const override {
    this->check_fields_sizes(st, n_fields, values, priors, out, diag);
    const std::size_t m = st.size(), n_out = names_.size();
    const auto& all = s_.particles;
    ParticleSet<Dim, Real> part;
    for (const Index j : st.j) {
      part.positions.push_back(all.positions[j]);
      part.volumes.push_back(all.volumes[j]);
      part.sides.push_back(all.sides[j]);
      if (!all.h.empty()) part.h.push_back(all.h[j]);
      if (!all.wall.empty()) part.wall.push_back(all.wall[j]);
    }
    part.sides_given = true;
    bool whole = false;  // the scheme failed on the stencil's particles alone: the case's from then on
    for (std::size_t f = 0; f < n_fields; ++f) {
      const std::vector<Real> field(values.begin() + static_cast<long>(f * m), values.begin() + static_cast<long>((f + 1) * m));
      const auto unit = std::find(field.begin(), field.end(), Real(1));
      const std::string what =
          unit != field.end()
              ? fmt::format("case {}, kernel {}, moment probe at particle {}: field 1 at its neighbour {}", s_.spec.name,
                            s_.kernel.name(), st.i, st.j[static_cast<std::size_t>(unit - field.begin())])
              : fmt::format("case {}, kernel {}, moment probe at particle {}: a prior gradient", s_.spec.name, s_.kernel.name(), st.i);
      const Vec<Dim, Real> g = needs_prior_gradient() ? priors[f] : Vec<Dim, Real>::Zero();
      ExternalValues v;
      std::size_t at = st.self;
      if (!whole) {
        const std::vector<Vec<Dim, Real>> prior(m, g);
        try {
          v = call(part, field, prior, what);
        } catch (const InputError&) {
          whole = true;
        }
      }
      if (whole) {
        std::vector<Real> spread(all.size(), Real(0));
        for (std::size_t k = 0; k < m; ++k) spread[st.j[k]] = field[k];
        v = call(all, spread, std::vector<Vec<Dim, Real>>(all.size(), g), what + " (on the whole case)");
        at = st.i;
      }
      for (std::size_t o = 0; o < n_out; ++o) out[f * n_out + o] = v.values[at][o];
      diag[f].status = v.status[at];
      diag[f].cond = v.cond[at];
      diag[f].n_neighbors = static_cast<int>(m);
    }
  }

 private:
  ExternalValues call(const ParticleSet<Dim, Real>& particles, const std::vector<Real>& f, const std::vector<Vec<Dim, Real>>& prior,
                      const std::string& what) const {
    return run_external<Dim>(ext_, protocol_particles<Dim>(particles, f, needs_prior_gradient() ? &prior : nullptr), s_.kernel.name(),
                             s_.smoothing, names_, what);
  }
  InputError refused() const { return InputError("scheme '" + scheme_.name() + "' is probed through evaluate_fields() only"); }
  const Setup<Dim>& s_;
  const Scheme<Dim, Real>& scheme_;
  const ExternalSpec& ext_;
  std::vector<std::string> names_;
};

}  // namespace

template <int Dim>
std::vector<CheckResult> moments_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims, int sample,
                                       const Tolerance& tol) {
  const auto outputs = scheme.outputs();
  int max_claim = -1;
  for (const int d : claims.degree) max_claim = std::max(max_claim, d);
  const auto basis = taylor_basis<Dim>(std::min(max_claim + 1, 4));
  std::vector<std::vector<Tally>> tally(n_particle_classes, std::vector<Tally>(outputs.size()));
  // Per class: the evenly spaced sample first, then the other members, until `sample` particles
  // could be evaluated (a corner particle may be singular for a high order where its neighbour
  // is not); a class none of whose particles can be evaluated is reported as such.
  for (const auto cls : s.spec.classes) {
    std::vector<Index> members;
    for (std::size_t i = 0; i < s.classes.size(); ++i)
      if (s.classes[i] == cls) members.push_back(static_cast<Index>(i));
    if (members.empty()) continue;
    std::vector<Index> order = sample_particles_of(members, static_cast<std::size_t>(sample));
    for (const Index i : members)
      if (std::find(order.begin(), order.end(), i) == order.end()) order.push_back(i);
    std::vector<Outcome> got;
    std::vector<Index> which;
    int evaluated = 0;
    for (const Index i : order) {
      got.push_back(moment_outcome<Dim>(s, scheme, claims, tol, basis, i));
      which.push_back(i);
      if (got.back().evaluated && ++evaluated == sample) break;
    }
    if (evaluated > 0) {  // only evaluated particles count: the others were skipped, not tested
      std::vector<Outcome> kept;
      std::vector<Index> kept_which;
      for (std::size_t n = 0; n < got.size(); ++n)
        if (got[n].evaluated) {
          kept.push_back(got[n]);
          kept_which.push_back(which[n]);
        }
      fold(kept, s.classes, kept_which, tally);
    } else {
      fold(got, s.classes, which, tally);
    }
  }
  std::vector<CheckResult> out;
  emit_degree_results<Dim>("moments", s, scheme.name(), outputs, claims, tally, static_cast<int>(std::min(max_claim + 1, 4)), false,
                           out);
  return out;
}

template <int Dim>
std::vector<CheckResult> in_process_moments_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                  const Claims<Dim>& claims, int sample, const Tolerance& tol) {
  const StencilCalls<Dim> probed(s, scheme, ext);
  return moments_check<Dim>(s, probed, claims, sample, tol);
}

template std::vector<CheckResult> moments_check<1>(const Setup<1>&, const Scheme<1, Real>&, const Claims<1>&, int, const Tolerance&);
template std::vector<CheckResult> moments_check<2>(const Setup<2>&, const Scheme<2, Real>&, const Claims<2>&, int, const Tolerance&);
template std::vector<CheckResult> moments_check<3>(const Setup<3>&, const Scheme<3, Real>&, const Claims<3>&, int, const Tolerance&);
template std::vector<CheckResult> in_process_moments_check<1>(const Setup<1>&, const Scheme<1, Real>&, const ExternalSpec&,
                                                                const Claims<1>&, int, const Tolerance&);
template std::vector<CheckResult> in_process_moments_check<2>(const Setup<2>&, const Scheme<2, Real>&, const ExternalSpec&,
                                                                const Claims<2>&, int, const Tolerance&);
template std::vector<CheckResult> in_process_moments_check<3>(const Setup<3>&, const Scheme<3, Real>&, const ExternalSpec&,
                                                                const Claims<3>&, int, const Tolerance&);

}  // namespace mfv::verify
