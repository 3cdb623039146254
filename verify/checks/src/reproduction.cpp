#include "mfv/verify/checks/reproduction.hpp"

#include "common.hpp"
#include "degree_tally.hpp"

#include "mfv/core/blocked_product.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <cstring>
#include <limits>

namespace mfv::verify {

namespace {

using namespace detail;

/// What the check judges for an operator's columns. Column q applied to the vector monomial
/// m_b e_c is a scalar functional of m_b: sum_t c_t (output o_t) over the terms on component c.
/// Each distinct functional (up to its sign; with its claim) is one slot, judged once: the
/// divergence's D_c u_c is the derivative d_c itself, the curl's -D_z u_y is d_z negated.
template <int Dim>
struct Derivation {
  struct Entry {
    std::size_t slot;
    int component;
    int sign;  ///< the column's functional on this component is sign * the slot's
  };
  std::vector<Output<Dim>> outputs;                             ///< per slot: its functional of m_b
  std::vector<std::vector<std::pair<std::size_t, int>>> terms;  ///< per slot: (scheme output, c_t)
  std::vector<Real> weight;  ///< per slot: sum_t |c_t| (the round-off of the combination scales with it)
  Claims<Dim> claims;        ///< per slot: its columns' claim
  std::vector<Output<Dim>> columns;             ///< the result rows (names only)
  std::vector<std::vector<Entry>> entries;      ///< per column: its slots
  std::vector<bool> vector_field;               ///< per column: it reads several components
  Claims<Dim> column_claims;
};

template <int Dim>
Derivation<Dim> derivation(const std::vector<OperatorColumn>& columns, const std::vector<Output<Dim>>& outputs,
                           const Claims<Dim>& column_claims) {
  Derivation<Dim> d;
  d.column_claims = column_claims;
  d.claims.piecewise = column_claims.piecewise;
  const int components = column_components(columns);
  for (std::size_t q = 0; q < columns.size(); ++q) {
    d.columns.push_back(Output<Dim>(columns[q].name, {}));
    d.vector_field.push_back(column_components({columns[q]}) > 1);
    d.entries.emplace_back();
    for (int c = 0; c < components; ++c) {
      std::vector<std::pair<std::size_t, int>> terms;
      for (const auto& t : columns[q].terms)
        if (t.component == c) terms.emplace_back(t.output, t.coefficient);
      if (terms.empty()) continue;  // the column does not read this component
      std::sort(terms.begin(), terms.end());
      const int sign = terms.front().second < 0 ? -1 : 1;
      for (auto& t : terms) t.second *= sign;
      const int claim = column_claims.degree[q];
      std::size_t slot = 0;
      while (slot < d.terms.size() && !(d.terms[slot] == terms && d.claims.degree[slot] == claim)) ++slot;
      if (slot == d.terms.size()) {
        Output<Dim> f(columns[q].name, {});
        Real weight = 0;
        for (const auto& [o, coefficient] : terms) {
          weight += static_cast<Real>(std::abs(coefficient));
          for (const auto& a : outputs[o].terms) f.terms.push_back({a.a, a.coefficient * coefficient});
        }
        d.outputs.push_back(std::move(f));
        d.terms.push_back(terms);
        d.weight.push_back(weight);
        d.claims.degree.push_back(claim);
      }
      d.entries[q].push_back({slot, c, sign});
    }
  }
  return d;
}

/// The numbers of a particle's first failure for one output, formatted only if fold() keeps it
/// as its class's example (a message per failing particle would cost four long double
/// conversions each, most of them never shown).
struct ReproductionFailure {
  std::size_t b = 0;
  int side = 0;
  Real estimate = 0, exact = 0, error = 0, allowed = 0;
};

/// The per-particle outcomes of a reproduction check as a map (the case's own particles, not
/// their periodic images).
template <int Dim>
void fill_map(const Setup<Dim>& s, const std::vector<Outcome>& outcomes, const std::vector<std::string>& names, int max_degree,
              ParticleMap& map) {
  const std::size_t n = outcomes.size();
  map.dimension = Dim;
  map.outputs = names;
  map.positions.assign(n, {0, 0, 0});
  map.particle_class.resize(n);
  map.achieved.assign(names.size(), std::vector<int>(n, -2));
  map.ratio.assign(names.size(), std::vector<double>(n, 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < Dim; ++a) map.positions[i][static_cast<std::size_t>(a)] = s.particles.positions[i][a];
    map.particle_class[i] = static_cast<int>(s.classes[i]);
    if (!outcomes[i].evaluated) continue;
    for (std::size_t o = 0; o < names.size(); ++o) {
      const int f = outcomes[i].first_failure[o];
      map.achieved[o][i] = f == std::numeric_limits<int>::max() ? max_degree : f - 1;
      map.ratio[o][i] = outcomes[i].worst_ratio[o];
    }
  }
}

/// The reproduction check proper, for any way of obtaining the estimates: est(i, side_index,
/// own, on_side, e) sets e[b * n_outputs + o] to the scheme's output o at particle i for the field
/// m_b(x - centre) restricted to side s.sides_present[side_index] (and its exact gradient as the
/// prior gradient there), for every b and o; own says whether particle i itself is on that side
/// (the prior gradient is the field's there, zero elsewhere); on_side holds the positions k in
/// s.neighbors.of(i), ascending, of the neighbours on that side (never empty: a side no
/// neighbour is on is skipped); diag[i] the particle's diagnostics (cond, status); mono =

template <int Dim, typename Estimate>
void reproduction_core(const Setup<Dim>& s, const std::string& scheme_name, const std::vector<Output<Dim>>& scheme_outputs,
                       bool prior_gradient, const Claims<Dim>& scheme_claims, const Derivation<Dim>* derive, int max_degree,
                       const std::vector<std::vector<Real>>& mono, const std::vector<Diagnostics<Real>>& diag, const Estimate& est,
                       const Tolerance& tol, std::vector<CheckResult>& out, ParticleMap* map) {
  const Real eps = static_cast<Real>(scheme_epsilon(scheme_name));
  const auto basis = taylor_basis<Dim>(max_degree);
  const auto n_particles = s.n_originals;
  const std::size_t n_scheme = scheme_outputs.size();
  // What is judged: the scheme's outputs, or the operator's columns per component.
  const auto& outputs = derive ? derive->outputs : scheme_outputs;
  const auto& claims = derive ? derive->claims : scheme_claims;
  const std::size_t n_out = outputs.size();
  // h^|a| and h^(1 - |a|) of output a (per particle with per-particle h: its own h_i).
  std::vector<Real> h_power(n_out), h_prior_power(n_out);
  const auto h_powers = [&](Real h, std::vector<Real>& power, std::vector<Real>& prior_power) {
    for (std::size_t o = 0; o < n_out; ++o) {
      power[o] = std::pow(h, outputs[o].order());
      prior_power[o] = std::pow(h, 1 - outputs[o].order());
    }
  };
  h_powers(s.h, h_power, h_prior_power);
  std::vector<Outcome> outcomes(n_particles, Outcome(n_out));
  std::vector<ReproductionFailure> failures(n_particles * n_out);
#pragma omp parallel
  {
    std::vector<Real> e_scheme(basis.size() * n_scheme), e_derived(derive ? basis.size() * n_out : 0);
    std::vector<Real>& e = derive ? e_derived : e_scheme;
    std::vector<std::size_t> on_side;
    std::vector<Real> power = h_power, prior_power = h_prior_power;
#pragma omp for schedule(dynamic, 16)
    for (long ii = 0; ii < static_cast<long>(n_particles); ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      Outcome& oc = outcomes[i];
      const auto& d = diag[i];
      if (d.status != SolveStatus::ok) continue;
      oc.evaluated = true;
      if (s.smoothing.per_particle) h_powers(s.particles.h[i], power, prior_power);
      const auto nb = s.neighbors.of(i);
      const Vec<Dim, Real> ri = s.particles.positions[i] - s.centre;
      for (std::size_t si = 0; si < s.sides_present.size(); ++si) {
        const int side = s.sides_present[si];
        on_side.clear();
        for (std::size_t k = 0; k < nb.size(); ++k)
          if (s.particles.sides[nb[k]] == side) on_side.push_back(k);
        if (on_side.empty()) continue;  // the field is zero on the whole stencil: trivially reproduced
        const bool own = s.particles.sides[i] == side;
        est(i, si, own, on_side, e_scheme);
        if (derive)
          for (std::size_t b = 0; b < basis.size(); ++b)
            for (std::size_t o = 0; o < n_out; ++o) {
              Real v = 0;
              for (const auto& [so, c] : derive->terms[o]) v += static_cast<Real>(c) * e_scheme[b * n_scheme + so];
              e[b * n_out + o] = v;
            }
        for (std::size_t b = 0; b < basis.size(); ++b) {
          const int p = degree<Dim>(basis[b]);
          // The largest |m_b| on the side, in two interleaved maxima (a shorter dependency chain;
          // a maximum does not depend on the order).
          Real big = 0, big_odd = 0;
          const Real* mb = mono[b].data();
          std::size_t u = 0;
          for (; u + 1 < on_side.size(); u += 2) {
            big = std::max(big, std::fabs(mb[nb[on_side[u]]]));
            big_odd = std::max(big_odd, std::fabs(mb[nb[on_side[u + 1]]]));
          }
          if (u < on_side.size()) big = std::max(big, std::fabs(mb[nb[on_side[u]]]));
          big = std::max(big, big_odd);
          for (std::size_t o = 0; o < n_out; ++o) {
            if (p >= oc.first_failure[o]) continue;  // already failed at a lower degree
            const Real estimate = e[b * n_out + o];
            const Real exact = own ? monomial_output<Dim>(outputs[o], basis[b], ri) : Real(0);
            Real scale = (derive ? derive->weight[o] : Real(1)) * big / power[o];
            if (own && prior_gradient)  // The prior gradient g_i enters with weights that scale like
              // h^(1 - |a|): its round-off counts too (a particle alone on its side has only that term).
              scale += monomial_gradient<Dim>(basis[b], ri).cwiseAbs().maxCoeff() * prior_power[o];
            const Real allowed = tolerance(tol, eps, d.cond, exact, scale);
            const Real err = std::fabs(estimate - exact);
            // The worst ratio is over the claimed degrees, failures included: > 1 exactly when
            // the check fails on its claims (docs/formats.md, worst_error_over_tolerance).
            if (p <= claims.for_class(o, s.classes[i])) oc.worst_ratio[o] = std::max(oc.worst_ratio[o], ratio_of(err, allowed));
            if (err <= allowed) continue;
            oc.first_failure[o] = p;
            failures[i * n_out + o] = ReproductionFailure{b, side, estimate, exact, err, allowed};
          }
        }
      }
    }
  }
  std::vector<Index> all(n_particles);
  for (std::size_t i = 0; i < n_particles; ++i) all[i] = static_cast<Index>(i);
  const auto message = [&](std::size_t i, const ReproductionFailure& f, int sign, const std::string& field) {
    const auto signed_ = [sign](Real v) { return sign > 0 ? v : Real(0) - v; };  // 0 - 0 is +0: no "-0" printed
    return fmt::format("particle {} (side {}), field {} on side {}: estimate {}, exact {}, error {} > tolerance {}", i,
                       s.particles.sides[i], field, f.side, format_significant(signed_(f.estimate), 10),
                       format_significant(signed_(f.exact), 10), format_significant(f.error, 3), format_significant(f.allowed, 3));
  };
  if (!derive) {
    if (map) fill_map<Dim>(s, outcomes, output_names<Dim>(outputs), max_degree, *map);
    std::vector<std::vector<Tally>> tally(n_particle_classes, std::vector<Tally>(n_out));
    fold(outcomes, s.classes, all, tally, [&](std::size_t i, std::size_t o) {
      const auto& f = failures[i * n_out + o];
      return message(i, f, 1, monomial_label<Dim>(basis[f.b]));
    });
    return emit_degree_results<Dim>("reproduction", s, scheme_name, outputs, claims, tally, max_degree, true, out);
  }
  // Per particle and column: the lowest failing degree over its slots (the first such entry is
  // its example), the worst ratio over them.
  const std::size_t n_col = derive->columns.size();
  std::vector<Outcome> by_column(n_particles, Outcome(n_col));
  std::vector<std::size_t> example_entry(n_particles * n_col, 0);
  for (std::size_t i = 0; i < n_particles; ++i) {
    by_column[i].evaluated = outcomes[i].evaluated;
    for (std::size_t q = 0; q < n_col; ++q)
      for (std::size_t k = 0; k < derive->entries[q].size(); ++k) {
        const std::size_t slot = derive->entries[q][k].slot;
        by_column[i].worst_ratio[q] = std::max(by_column[i].worst_ratio[q], outcomes[i].worst_ratio[slot]);
        if (outcomes[i].first_failure[slot] < by_column[i].first_failure[q]) {
          by_column[i].first_failure[q] = outcomes[i].first_failure[slot];
          example_entry[i * n_col + q] = k;
        }
      }
  }
  if (map) {
    std::vector<std::string> names;
    for (const auto& c : derive->columns) names.push_back(c.name);
    fill_map<Dim>(s, by_column, names, max_degree, *map);
  }
  std::vector<std::vector<Tally>> tally(n_particle_classes, std::vector<Tally>(n_col));
  fold(by_column, s.classes, all, tally, [&](std::size_t i, std::size_t q) {
    const auto& entry = derive->entries[q][example_entry[i * n_col + q]];
    const auto& f = failures[i * n_out + entry.slot];
    std::string field = monomial_label<Dim>(basis[f.b]);
    if (derive->vector_field[q]) field = fmt::format("{} e_{}", field, entry.component + 1);
    return message(i, f, entry.sign, field);
  });
  emit_degree_results<Dim>("reproduction", s, scheme_name, derive->columns, derive->column_claims, tally, max_degree, true, out);
}


template <int Dim>
int reproduction_degree(const Claims<Dim>& claims) {
  int max_claim = -1;
  for (const int d : claims.degree) max_claim = std::max(max_claim, d);
  return std::min(max_claim + 1, 4);
}


}  // namespace

template <int Dim>
std::vector<CheckResult> reproduction_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims,
                                            const Tolerance& tol, const std::vector<OperatorColumn>* columns, ParticleMap* map) {
  std::vector<CheckResult> out;
  const auto derive = columns ? std::optional(derivation<Dim>(*columns, scheme.outputs(), claims)) : std::nullopt;
  const auto aw = all_weights(s, scheme);
  const int max_degree = reproduction_degree(claims);
  const auto basis = taylor_basis<Dim>(max_degree);
  const auto mono = monomial_table(s, max_degree);
  const bool prior = scheme.needs_prior_gradient();
  const std::size_t n_out = scheme.outputs().size();
  // e[b][o] = sum over the neighbours k on the side (ascending) of w_ok m_b(x_k), then the prior
  // gradient's terms: the neighbours on the side gathered once, the sums as blocked dot products.
  // (The copies are of the values' bytes: an x87 load and store of a long double costs ten
  // times a 16-byte move.)
  const auto copy = [](Real& to, const Real& from) { std::memcpy(&to, &from, sizeof(Real)); };
  const auto est = [&](std::size_t i, std::size_t, bool own, const std::vector<std::size_t>& on_side, std::vector<Real>& e) {
    thread_local std::vector<Real> wk, mk;
    const auto nb = s.neighbors.of(i);
    const auto& w = aw.w[i];
    const std::size_t nu = on_side.size();
    // Every neighbour on the side (the usual case): the weights' rows are the operand as they are.
    const bool all = nu == nb.size() && w.n_stencil == nb.size();
    if (!all) wk.resize(n_out * nu);
    mk.resize(basis.size() * nu);
    for (std::size_t u = 0; u < nu; ++u) {
      const std::size_t k = on_side[u];
      if (!all)
        for (std::size_t o = 0; o < n_out; ++o) copy(wk[o * nu + u], w.phi[o * w.n_stencil + k]);
      for (std::size_t b = 0; b < basis.size(); ++b) copy(mk[b * nu + u], mono[b][nb[k]]);
    }
    blocked_product(mk.data(), all ? w.phi.data() : wk.data(), basis.size(), n_out, nu,
                    [&](std::size_t b, std::size_t o, Real v) { e[b * n_out + o] = v; });
    if (prior && own)
      for (std::size_t b = 0; b < basis.size(); ++b) {
        const Vec<Dim, Real> g = monomial_gradient<Dim>(basis[b], Vec<Dim, Real>(s.particles.positions[i] - s.centre));
        for (std::size_t o = 0; o < n_out; ++o)
          for (int a = 0; a < Dim; ++a) e[b * n_out + o] += w.prior[o * Dim + static_cast<std::size_t>(a)] * g[a];
      }
  };
  reproduction_core<Dim>(s, scheme.name(), scheme.outputs(), prior, claims, derive ? &*derive : nullptr, max_degree, mono, aw.d, est,
                         tol, out, map);
  return out;
}

/// The particle set of a case with field f (and its prior gradient f_x, ... when asked for), as an

template <int Dim>
std::vector<CheckResult> external_reproduction_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                     const Claims<Dim>& claims, const Tolerance& tol,
                                                     const std::vector<OperatorColumn>* columns, ParticleMap* map) {
  std::vector<CheckResult> out;
  const auto derive = columns ? std::optional(derivation<Dim>(*columns, scheme.outputs(), claims)) : std::nullopt;
  const int max_degree = reproduction_degree(claims);
  const auto basis = taylor_basis<Dim>(max_degree);
  const auto mono = monomial_table(s, max_degree);
  const auto outputs = scheme.outputs();
  const auto names = output_names<Dim>(outputs);
  const std::size_t n = s.particles.size();
  // One call per (side, monomial), run concurrently (the calls are independent processes); the
  // error reported is that of the first failing call in this order, whatever the thread count.
  const std::size_t n_calls = s.sides_present.size() * basis.size();
  std::vector<ExternalValues> calls(n_calls);
  ExceptionCollector errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (long cc = 0; cc < static_cast<long>(n_calls); ++cc)
    errors.run(cc, [&] {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t si = c / basis.size(), b = c % basis.size();
      const int side = s.sides_present[si];
      std::vector<Real> f(n, Real(0));
      std::vector<Vec<Dim, Real>> g(n, Vec<Dim, Real>::Zero());
      for (std::size_t j = 0; j < n; ++j) {
        if (s.particles.sides[j] != side) continue;
        f[j] = mono[b][j];
        g[j] = monomial_gradient<Dim>(basis[b], Vec<Dim, Real>(s.particles.positions[j] - s.centre));
      }
      const std::string what =
          fmt::format("case {}, kernel {}, field {} on side {}", s.spec.name, s.kernel.name(), monomial_label<Dim>(basis[b]), side);
      calls[c] = run_external<Dim>(ext, with_field(s, f, ext.needs_prior_gradient ? &g : nullptr), s.kernel.name(), s.smoothing, names, what);
    });
  errors.rethrow();
  std::vector<Diagnostics<Real>> diag(n);
  for (const auto& v : calls)
    for (std::size_t i = 0; i < n; ++i) {
      diag[i].cond = std::max(diag[i].cond, v.cond[i]);
      diag[i].status = std::max(diag[i].status, v.status[i]);
    }
  const auto est = [&](std::size_t i, std::size_t si, bool, const std::vector<std::size_t>&, std::vector<Real>& e) {
    for (std::size_t b = 0; b < basis.size(); ++b)
      for (std::size_t o = 0; o < outputs.size(); ++o) e[b * outputs.size() + o] = calls[si * basis.size() + b].values[i][o];
  };
  reproduction_core<Dim>(s, scheme.name(), outputs, ext.needs_prior_gradient, claims, derive ? &*derive : nullptr, max_degree, mono,
                         diag, est, tol, out, map);
  return out;
}

template std::vector<CheckResult> reproduction_check<1>(const Setup<1>&, const Scheme<1, Real>&, const Claims<1>&, const Tolerance&,
                                                        const std::vector<OperatorColumn>*, ParticleMap*);
template std::vector<CheckResult> reproduction_check<2>(const Setup<2>&, const Scheme<2, Real>&, const Claims<2>&, const Tolerance&,
                                                        const std::vector<OperatorColumn>*, ParticleMap*);
template std::vector<CheckResult> reproduction_check<3>(const Setup<3>&, const Scheme<3, Real>&, const Claims<3>&, const Tolerance&,
                                                        const std::vector<OperatorColumn>*, ParticleMap*);
template std::vector<CheckResult> external_reproduction_check<1>(const Setup<1>&, const Scheme<1, Real>&, const ExternalSpec&,
                                                                 const Claims<1>&, const Tolerance&,
                                                                 const std::vector<OperatorColumn>*, ParticleMap*);
template std::vector<CheckResult> external_reproduction_check<2>(const Setup<2>&, const Scheme<2, Real>&, const ExternalSpec&,
                                                                 const Claims<2>&, const Tolerance&,
                                                                 const std::vector<OperatorColumn>*, ParticleMap*);
template std::vector<CheckResult> external_reproduction_check<3>(const Setup<3>&, const Scheme<3, Real>&, const ExternalSpec&,
                                                                 const Claims<3>&, const Tolerance&,
                                                                 const std::vector<OperatorColumn>*, ParticleMap*);

}  // namespace mfv::verify
