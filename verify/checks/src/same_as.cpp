#include "mfv/verify/checks/same_as.hpp"

#include "common.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mfv::verify {

namespace {

using namespace detail;

/// f(x) = sin(1.3 u_0 + 0.4) + cos(0.9 u_1 - 0.2) + exp(0.5 u_2), u = (x - centre) / L, L the
/// half-extent of the case; and its gradient.
template <int Dim>
void smooth_field(const Setup<Dim>& s, std::vector<Real>& f, std::vector<Vec<Dim, Real>>& g) {
  Real extent = s.h;
  for (const auto& x : s.particles.positions) extent = std::max(extent, (x - s.centre).cwiseAbs().maxCoeff());
  const Real L = extent;
  const std::size_t n = s.particles.size();
  f.assign(n, Real(0));
  g.assign(n, Vec<Dim, Real>::Zero());
  for (std::size_t j = 0; j < n; ++j) {
    const Vec<Dim, Real> u = (s.particles.positions[j] - s.centre) / L;
    f[j] += std::sin(Real(1.3) * u[0] + Real(0.4));
    g[j][0] += Real(1.3) / L * std::cos(Real(1.3) * u[0] + Real(0.4));
    if constexpr (Dim >= 2) {
      f[j] += std::cos(Real(0.9) * u[1] - Real(0.2));
      g[j][1] -= Real(0.9) / L * std::sin(Real(0.9) * u[1] - Real(0.2));
    }
    if constexpr (Dim >= 3) {
      f[j] += std::exp(Real(0.5) * u[2]);
      g[j][2] += Real(0.5) / L * std::exp(Real(0.5) * u[2]);
    }
  }
}

/// For each output of the scheme, the index of the same derivative among the built-in's outputs.
template <int Dim>
std::vector<std::size_t> matching_outputs(const Scheme<Dim, Real>& scheme, const Scheme<Dim, Real>& builtin) {
  const auto user_outputs = scheme.outputs(), ref_outputs = builtin.outputs();
  std::vector<std::size_t> ref_index;
  for (const auto& a : user_outputs) {
    const auto it = std::find(ref_outputs.begin(), ref_outputs.end(), a);
    if (it == ref_outputs.end())
      throw InputError(fmt::format("scheme '{}' claims to equal '{}', which has no output {} in {}D", scheme.name(), builtin.name(),
                                   derivative_name<Dim>(a), Dim));
    ref_index.push_back(static_cast<std::size_t>(it - ref_outputs.begin()));
  }
  return ref_index;
}

/// The scheme's values and diagnostics on the field f (prior gradient g) at every particle: one
/// subprocess call for an external scheme, else evaluate() per particle.
template <int Dim>
struct UserValues {
  std::vector<std::vector<Real>> values;  ///< [particle][output]
  std::vector<Diagnostics<Real>> diagnostics;
};

template <int Dim>
UserValues<Dim> evaluate_user(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec* ext,
                              const std::vector<Real>& f, const std::vector<Vec<Dim, Real>>& g) {
  const std::size_t n = s.particles.size(), n_out = scheme.outputs().size();
  UserValues<Dim> user{std::vector<std::vector<Real>>(n, std::vector<Real>(n_out)), std::vector<Diagnostics<Real>>(n)};
  if (ext) {
    const auto v = run_external<Dim>(*ext, with_field(s, f, ext->needs_prior_gradient ? &g : nullptr), s.kernel.name(), s.h,
                                     output_names<Dim>(scheme.outputs()),
                                     fmt::format("case {}, kernel {}, smooth field", s.spec.name, s.kernel.name()));
    for (std::size_t i = 0; i < n; ++i) {
      user.values[i] = v.values[i];
      user.diagnostics[i].cond = v.cond[i];
      user.diagnostics[i].status = v.status[i];
    }
    return user;
  }
  ExceptionCollector errors;
#pragma omp parallel
  {
    Stencil<Dim, Real> st;
#pragma omp for schedule(dynamic, 16)
    for (long ii = 0; ii < static_cast<long>(n); ++ii)
      errors.run(ii, [&] {
        const auto i = static_cast<std::size_t>(ii);
        build_stencil(s.particles, s.neighbors, s.kernel, s.h, static_cast<Index>(i), scheme.kernel_order(), st);
        SchemeInput<Dim, Real> in{st, f, std::nullopt};
        if (scheme.needs_prior_gradient()) in.prior_gradient = g[i];
        user.diagnostics[i] = scheme.evaluate(in, user.values[i]);
      });
  }
  errors.rethrow();
  return user;
}

/// Per (class, output): the particles compared, those neither scheme evaluated, the worst
/// difference over its tolerance and the first example above it.
struct Unit {
  std::size_t particles = 0, not_evaluated = 0;
  double worst = 0;
  std::string example;
};

/// Compares the user's values with the built-in's, particle by particle, into per-class units.
template <int Dim>
std::vector<std::vector<Unit>> compare_values(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Scheme<Dim, Real>& builtin,
                                              const std::vector<std::size_t>& ref_index, const AllWeights<Dim>& aw,
                                              const UserValues<Dim>& user, const std::vector<Real>& f,
                                              const std::vector<Vec<Dim, Real>>& g, const Tolerance& tol) {
  const auto names = output_names<Dim>(scheme.outputs());
  const std::size_t n = s.particles.size(), n_out = ref_index.size();
  const Real eps = static_cast<Real>(scheme_epsilon(scheme.name()));
  std::vector<std::vector<Unit>> units(n_particle_classes, std::vector<Unit>(n_out));
  for (std::size_t i = 0; i < n; ++i) {
    const auto nb = s.neighbors.of(i);
    const auto& w = aw.w[i];
    const auto& user_diag = user.diagnostics[i];
    for (std::size_t o = 0; o < n_out; ++o) {
      Unit& u = units[static_cast<std::size_t>(s.classes[i])][o];
      ++u.particles;
      const bool ref_ok = aw.d[i].status == SolveStatus::ok, user_ok = user_diag.status == SolveStatus::ok;
      if (ref_ok != user_ok) {
        if (u.example.empty())
          u.example = fmt::format("particle {}: status {} from {}, {} from {}", i, to_string(user_diag.status), scheme.name(),
                                  to_string(aw.d[i].status), builtin.name());
        u.worst = std::numeric_limits<double>::infinity();
        continue;
      }
      if (!ref_ok) {
        ++u.not_evaluated;
        continue;
      }
      const std::size_t c = ref_index[o];
      // scale as for stored references: (sum_j |phi_j|) max_j |f_j| (+ |prior weight . prior|)
      Real ref = 0, sum_w = 0, max_f = 0;
      for (std::size_t k = 0; k < nb.size(); ++k) {
        ref += w.at(c, k) * f[nb[k]];
        sum_w += std::fabs(w.at(c, k));
        max_f = std::max(max_f, std::fabs(f[nb[k]]));
      }
      Real scale = sum_w * max_f;
      if (builtin.needs_prior_gradient())
        for (int a = 0; a < Dim; ++a) {
          ref += w.prior[c * Dim + static_cast<std::size_t>(a)] * g[i][a];
          scale += std::fabs(w.prior[c * Dim + static_cast<std::size_t>(a)] * g[i][a]);
        }
      const Real cond = std::max(aw.d[i].cond, user_diag.cond);
      const Real allowed = tolerance(tol, eps, cond, ref, scale);
      const Real err = std::fabs(user.values[i][o] - ref);
      const double ratio = allowed > 0 ? static_cast<double>(err / allowed) : (err > 0 ? std::numeric_limits<double>::infinity() : 0);
      if (ratio > 1 && u.example.empty())
        u.example = fmt::format("particle {}: {} {} = {}, {} {}, difference {} > tolerance {}", i, scheme.name(), names[o],
                                format_significant(user.values[i][o], 12), builtin.name(), format_significant(ref, 12),
                                format_significant(err, 3), format_significant(allowed, 3));
      u.worst = std::max(u.worst, ratio);
    }
  }
  return units;
}

}  // namespace

template <int Dim>
std::vector<CheckResult> same_as_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec* ext,
                                       const std::string& builtin_name, const Tolerance& tol) {
  const auto builtin = make_scheme<Dim, Real>(builtin_name);
  const auto ref_index = matching_outputs<Dim>(scheme, *builtin);
  std::vector<Real> f;
  std::vector<Vec<Dim, Real>> g;
  smooth_field(s, f, g);
  const auto aw = all_weights(s, *builtin);
  const auto user = evaluate_user<Dim>(s, scheme, ext, f, g);
  const auto units = compare_values<Dim>(s, scheme, *builtin, ref_index, aw, user, f, g, tol);
  const auto names = output_names<Dim>(scheme.outputs());
  std::vector<CheckResult> out;
  for (const auto cls : s.spec.classes)
    for (std::size_t o = 0; o < ref_index.size(); ++o) {
      const Unit& u = units[static_cast<std::size_t>(cls)][o];
      if (u.particles == 0) continue;
      CheckResult r;
      r.type = "same-as";
      r.case_name = s.spec.name;
      r.kernel = s.kernel.name();
      r.scheme = scheme.name();
      r.particle_class = to_string(cls);
      r.derivative = names[o];
      r.dimension = Dim;
      r.id = unit_id("same-as", s.spec.name, r.kernel, r.scheme) + "/" + r.particle_class + "/" + r.derivative;
      r.n_particles = u.particles;
      r.n_not_evaluated = u.not_evaluated;
      r.worst_ratio = u.worst;
      if (u.worst > 1) {
        r.status = CheckStatus::fail;
        r.message = fmt::format("{} {}D {} {}: differs from {} (which it claims to equal): {} (worst error / tolerance of the "
                                "class {})",
                                scheme.name(), Dim, r.particle_class, names[o], builtin_name, u.example, format_significant(u.worst, 3));
      } else {
        r.message = fmt::format("equals {} to {:.3g} of the round-off tolerance", builtin_name, u.worst);
      }
      out.push_back(r);
    }
  return out;
}

template std::vector<CheckResult> same_as_check<1>(const Setup<1>&, const Scheme<1, Real>&, const ExternalSpec*, const std::string&,
                                                   const Tolerance&);
template std::vector<CheckResult> same_as_check<2>(const Setup<2>&, const Scheme<2, Real>&, const ExternalSpec*, const std::string&,
                                                   const Tolerance&);
template std::vector<CheckResult> same_as_check<3>(const Setup<3>&, const Scheme<3, Real>&, const ExternalSpec*, const std::string&,
                                                   const Tolerance&);

}  // namespace mfv::verify
