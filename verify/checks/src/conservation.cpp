#include "mfv/verify/checks/conservation.hpp"

#include "common.hpp"

#include "mfv/core/format.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace mfv::verify {

namespace {

using namespace detail;

/// The positions of the first derivatives among the scheme's outputs, d_x first.
template <int Dim>
std::vector<std::size_t> gradient_outputs(const Scheme<Dim, Real>& scheme, const std::string& name) {
  std::vector<std::size_t> g;
  for (const auto& q : operator_columns<Dim>(name, scheme.outputs(), Operator::gradient)) g.push_back(q.terms.front().output);
  return g;
}

/// The original a row copies (itself but for a periodic image).
template <int Dim>
Index original(const Setup<Dim>& s, Index row) {
  return s.origin.empty() ? row : s.origin[row];
}

/// Where i appears in the stencil of the original of row j (as seen from it: i itself, or on a
/// periodic case the image of i displaced as i is from j), if it does.
template <int Dim>
std::optional<std::size_t> partner(const Setup<Dim>& s, Index i, Index j) {
  const Index k = original(s, j);
  const auto nk = s.neighbors.of(k);
  if (s.origin.empty()) {
    const auto at = std::lower_bound(nk.begin(), nk.end(), i);
    if (at != nk.end() && *at == i) return static_cast<std::size_t>(at - nk.begin());
    return std::nullopt;
  }
  // x_r - x_k should be x_i - x_j: the row r of i's copies nearest that offset (the shifts are
  // multiples of the box lengths, exact up to the rounding of the sums).
  const Vec<Dim, Real> want = s.particles.positions[k] + (s.particles.positions[i] - s.particles.positions[j]);
  std::optional<std::size_t> best;
  Real best_d = 0;
  for (std::size_t q = 0; q < nk.size(); ++q) {
    if (original(s, nk[q]) != i) continue;
    const Real d = (s.particles.positions[nk[q]] - want).cwiseAbs().maxCoeff();
    if (!best || d < best_d) best = q, best_d = d;
  }
  return best;
}

template <int Dim>
CheckResult base_result(const Setup<Dim>& s, const char* type, const std::string& name, bool claimed) {
  CheckResult r;
  r.type = type;
  r.id = unit_id(type, s.spec.name, s.kernel.name(), name);
  r.case_name = s.spec.name;
  r.kernel = s.kernel.name();
  r.scheme = name;
  r.dimension = Dim;
  r.claimed = claimed ? 1 : 0;
  r.n_particles = s.n_originals;
  return r;
}

/// The verdict from the worst residual / tolerance over the sums (> 1: does not hold).
void conclude(CheckResult& r, double worst, std::size_t not_evaluated, const std::string& where, const std::string& what) {
  r.worst_ratio = worst;
  r.n_not_evaluated = not_evaluated;
  const bool holds = worst <= 1 && not_evaluated == 0;
  r.achieved = holds ? 1 : 0;
  r.status = holds || r.claimed == 0 ? CheckStatus::pass : CheckStatus::fail;
  r.better = holds && r.claimed == 0;
  if (not_evaluated > 0)
    r.message = fmt::format("{} cannot be established: {} particles not evaluated (singular or ill-conditioned)", what, not_evaluated);
  else
    r.message = fmt::format("{} {}{}: worst residual / tolerance {}{}", what, holds ? "holds" : "does not hold",
                            r.claimed ? " (claimed)" : " (not claimed)", format_significant(worst, 3), holds ? "" : ", at " + where);
}

}  // namespace

template <int Dim>
CheckResult conservation_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const std::string& name, bool claimed,
                               const Tolerance& tol) {
  const auto g = gradient_outputs(scheme, name);
  CheckResult r = base_result(s, "conservation", name, claimed);
  const auto aw = all_weights(s, scheme);
  const std::size_t n = s.n_originals;  // on a periodic case a weight on an image sums into its original's column
  const Real eps = static_cast<Real>(scheme_epsilon(name));
  // Column sums in particle order (deterministic): sum[a][k] and its scale.
  std::vector<Real> sum(Dim * n, Real(0)), scale(Dim * n, Real(0));
  std::size_t not_evaluated = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (aw.d[i].status != SolveStatus::ok) {
      ++not_evaluated;
      continue;
    }
    const auto nb = s.neighbors.of(i);
    const Real vi = s.particles.volumes[i];
    for (int a = 0; a < Dim; ++a)
      for (std::size_t k = 0; k < nb.size(); ++k) {
        const Real t = vi * aw.w[i].at(g[static_cast<std::size_t>(a)], k);
        const std::size_t col = static_cast<std::size_t>(a) * n + original(s, nb[k]);
        sum[col] += t;
        scale[col] += std::fabs(t);
      }
  }
  double worst = 0;
  std::string where;
  for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a)
    for (std::size_t k = 0; k < n; ++k) {
      const double ratio = ratio_of(std::fabs(sum[a * n + k]), tolerance(tol, eps, 1, 0, scale[a * n + k]));
      if (ratio > worst) {
        worst = ratio;
        where = fmt::format("particle {} ({}): sum_i V_i phi_ik = {}, scale sum_i V_i |phi_ik| = {}", k, derivative_name<Dim>(axis_index<Dim>(static_cast<int>(a), 1)),
                            format_significant(sum[a * n + k], 3), format_significant(scale[a * n + k], 3));
      }
    }
  conclude(r, worst, not_evaluated, where, fmt::format("{} {}D: sum_i V_i G_i = 0", name, Dim));
  return r;
}

template <int Dim>
CheckResult adjoint_check(const Setup<Dim>& s, const Scheme<Dim, Real>& gradient, const std::string& name,
                          const Scheme<Dim, Real>& divergence, const std::string& divergence_name, bool claimed, const Tolerance& tol) {
  const auto g = gradient_outputs(gradient, name);
  const auto dg = gradient_outputs(divergence, divergence_name);
  CheckResult r = base_result(s, "adjoint", name, claimed);
  const auto phi = all_weights(s, gradient);
  AllWeights<Dim> own;
  if (&gradient != &divergence) own = all_weights(s, divergence);
  const auto& psi = &gradient == &divergence ? phi : own;
  const std::size_t n = s.n_originals;
  const Real eps = std::max(static_cast<Real>(scheme_epsilon(name)), static_cast<Real>(scheme_epsilon(divergence_name)));
  std::size_t not_evaluated = 0;
  for (std::size_t i = 0; i < n; ++i) not_evaluated += phi.d[i].status != SolveStatus::ok || psi.d[i].status != SolveStatus::ok;
  double worst = 0;
  std::string where;
  if (not_evaluated == 0)
    for (std::size_t i = 0; i < n; ++i) {
      const auto nb = s.neighbors.of(i);
      const Real vi = s.particles.volumes[i];
      for (int a = 0; a < Dim; ++a) {
        const std::size_t ga = g[static_cast<std::size_t>(a)], da = dg[static_cast<std::size_t>(a)];
        // The row's scale: both schemes' sums at i (the self entries are sums of the stencil's terms).
        Real row = 0;
        for (std::size_t k = 0; k < nb.size(); ++k) row += vi * (std::fabs(phi.w[i].at(ga, k)) + std::fabs(psi.w[i].at(da, k)));
        const Real allowed = tolerance(tol, eps, 1, 0, row);
        for (std::size_t k = 0; k < nb.size(); ++k) {
          const Index j = original(s, nb[k]);
          const auto back_at = partner(s, static_cast<Index>(i), nb[k]);
          const Real back = back_at ? psi.w[j].at(da, *back_at) : Real(0);
          const Real residual = vi * phi.w[i].at(ga, k) + s.particles.volumes[j] * back;
          const double ratio = ratio_of(std::fabs(residual), allowed);
          if (ratio > worst) {
            worst = ratio;
            where = fmt::format("particles {}, {} ({}): V_i phi_ik + V_k psi_ki = {}, row scale {}", i, nb[k],
                                derivative_name<Dim>(axis_index<Dim>(a, 1)), format_significant(residual, 3), format_significant(row, 3));
          }
        }
      }
    }
  conclude(r, worst, not_evaluated, where,
                fmt::format("{} {}D with the divergence of {}: sum_i V_i u_i . G(f)_i + sum_i V_i f_i D(u)_i = 0", name, Dim,
                            divergence_name));
  return r;
}

template CheckResult conservation_check<1>(const Setup<1>&, const Scheme<1, Real>&, const std::string&, bool, const Tolerance&);
template CheckResult conservation_check<2>(const Setup<2>&, const Scheme<2, Real>&, const std::string&, bool, const Tolerance&);
template CheckResult conservation_check<3>(const Setup<3>&, const Scheme<3, Real>&, const std::string&, bool, const Tolerance&);
template CheckResult adjoint_check<1>(const Setup<1>&, const Scheme<1, Real>&, const std::string&, const Scheme<1, Real>&,
                                      const std::string&, bool, const Tolerance&);
template CheckResult adjoint_check<2>(const Setup<2>&, const Scheme<2, Real>&, const std::string&, const Scheme<2, Real>&,
                                      const std::string&, bool, const Tolerance&);
template CheckResult adjoint_check<3>(const Setup<3>&, const Scheme<3, Real>&, const std::string&, const Scheme<3, Real>&,
                                      const std::string&, bool, const Tolerance&);

}  // namespace mfv::verify
