// Internal to the checks: a scheme's values at every particle against a reference scheme's
// (long double) effective weights, to the round-off model of stored references, per particle class
// and output. The same-as check (a loaded scheme against the built-in it claims to equal) and the
// precision check (a built-in's double paths against its long double) share it. Not installed.
#pragma once

#include "common.hpp"

#include "mfv/core/format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mfv::verify::detail {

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

/// Values and diagnostics of the scheme under test at every particle, in the reference scalar.
template <int Dim>
struct UserValues {
  std::vector<std::vector<Real>> values;  ///< [particle][output]
  std::vector<Diagnostics<Real>> diagnostics;
};

/// Per (class, output): the particles compared, those neither scheme evaluated, the worst
/// difference over its tolerance and the first example above it.
struct Unit {
  std::size_t particles = 0, not_evaluated = 0;
  double worst = 0;
  std::string example;
};

/// Compares the values under test (named `label` in messages) with those of the reference scheme's
/// weights `aw`, particle by particle, into per-class units; ref_index[o]: the reference output of
/// output o; eps: the unit round-off of the arithmetic under test. targets: the particles compared
/// (empty: all). expected_worse(i): whether a status worse than the reference's (ill-conditioned
/// or singular where the reference is ok) is what the arithmetic under test should report at
/// particle i; such a particle counts as not evaluated, any other status difference fails.
template <int Dim>
std::vector<std::vector<Unit>> compare_values(const Setup<Dim>& s, const std::string& label, const Scheme<Dim, Real>& builtin,
                                              const std::vector<std::size_t>& ref_index, const AllWeights<Dim>& aw,
                                              const UserValues<Dim>& user, const std::vector<Real>& f,
                                              const std::vector<Vec<Dim, Real>>& g, const Tolerance& tol, Real eps,
                                              const std::vector<Index>& targets = {},
                                              const std::function<bool(std::size_t)>& expected_worse = {}) {
  const auto names = output_names<Dim>(builtin.outputs());
  const std::size_t n = targets.empty() ? s.n_originals : targets.size(), n_out = ref_index.size();
  std::vector<std::vector<Unit>> units(n_particle_classes, std::vector<Unit>(n_out));
  for (std::size_t t = 0; t < n; ++t) {
    const std::size_t i = targets.empty() ? t : static_cast<std::size_t>(targets[t]);
    const auto nb = s.neighbors.of(i);
    const auto& w = aw.w[i];
    const auto& user_diag = user.diagnostics[i];
    for (std::size_t o = 0; o < n_out; ++o) {
      Unit& u = units[static_cast<std::size_t>(s.classes[i])][o];
      ++u.particles;
      const bool ref_ok = aw.d[i].status == SolveStatus::ok, user_ok = user_diag.status == SolveStatus::ok;
      if (ref_ok && !user_ok && expected_worse && expected_worse(i)) {
        ++u.not_evaluated;
        continue;
      }
      if (ref_ok != user_ok) {
        if (u.example.empty())
          u.example = fmt::format("particle {}: status {} from {}, {} from {}", i, to_string(user_diag.status), label,
                                  to_string(aw.d[i].status), builtin.name());
        u.worst = std::numeric_limits<double>::infinity();
        continue;
      }
      if (!ref_ok) {
        ++u.not_evaluated;
        continue;
      }
      const std::size_t c = ref_index[o];
      // scale as for stored references: (sum_j |phi_j|) max_j |f_j| (+ the prior's, prior_scale)
      Real ref = 0, sum_w = 0, max_f = 0;
      for (std::size_t k = 0; k < nb.size(); ++k) {
        ref += w.at(c, k) * f[nb[k]];
        sum_w += std::fabs(w.at(c, k));
        max_f = std::max(max_f, std::fabs(f[nb[k]]));
      }
      Real scale = sum_w * max_f;
      if (builtin.needs_prior_gradient()) {
        for (int a = 0; a < Dim; ++a) ref += w.prior[c * Dim + static_cast<std::size_t>(a)] * g[i][a];
        scale += prior_scale<Dim>(&w.prior[c * Dim], g[i]);
      }
      const Real cond = std::max(aw.d[i].cond, user_diag.cond);
      const Real allowed = tolerance(tol, eps, cond, ref, scale);
      const Real err = std::fabs(user.values[i][o] - ref);
      const double ratio = allowed > 0 ? static_cast<double>(err / allowed) : (err > 0 ? std::numeric_limits<double>::infinity() : 0);
      if (ratio > 1 && u.example.empty())
        u.example = fmt::format("particle {}: {} {} = {}, {} {}, difference {} > tolerance {}", i, label, names[c],
                                format_significant(user.values[i][o], 12), builtin.name(), format_significant(ref, 12),
                                format_significant(err, 3), format_significant(allowed, 3));
      u.worst = std::max(u.worst, ratio);
    }
  }
  return units;
}

/// One result per (class, output) with particles: `pass_text` for a pass (the worst ratio is
/// appended), `fail_text` for a failure (the first example and the worst ratio are appended).
template <int Dim>
std::vector<CheckResult> unit_results(const Setup<Dim>& s, const std::string& type, const std::string& id_prefix,
                                      const std::string& scheme, const std::vector<std::string>& names,
                                      const std::vector<std::vector<Unit>>& units, const std::string& fail_text,
                                      const std::string& pass_text) {
  std::vector<CheckResult> out;
  for (const auto cls : s.spec.classes)
    for (std::size_t o = 0; o < names.size(); ++o) {
      const Unit& u = units[static_cast<std::size_t>(cls)][o];
      if (u.particles == 0) continue;
      CheckResult r = class_result<Dim>(s, type, id_prefix, scheme, cls, names[o]);
      r.n_particles = u.particles;
      r.n_not_evaluated = u.not_evaluated;
      r.worst_ratio = u.worst;
      if (u.worst > 1) {
        r.status = CheckStatus::fail;
        r.message = fmt::format("{} {}D {} {}: {}: {} (worst error / tolerance of the class {})", scheme, Dim, r.particle_class,
                                names[o], fail_text, u.example, format_significant(u.worst, 3));
      } else {
        r.message = fmt::format("{} to {:.3g} of the round-off tolerance", pass_text, u.worst);
      }
      out.push_back(r);
    }
  return out;
}

}  // namespace mfv::verify::detail
