// Kernels: Cartesian derivatives of radial profiles, and a run-time handle chosen by name.
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/types.hpp"
#include "mfv/kernels/profiles.hpp"

#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace mfv {

/// Highest kernel derivative order the library computes (third derivatives, for k = 3).
inline constexpr int max_kernel_derivative_order = 3;

namespace kernels {

/// Writes D^t w(|rho|) for every multi-index t with |t| <= max_order, in canonical order, into
/// out (size n_taylor_terms(Dim, max_order)). rho = r / h is dimensionless, the derivatives
/// are taken with respect to rho (that is, with respect to x_j for r = x_j - x_i) and the
/// profile is unnormalised: the physical derivative is
///   D^t W(r, h) = normalisation / h^(Dim + |t|) * out[t].
/// Radial formulas, n = rho / q:
///   D_a w    = w'/q rho_a
///   D_ab w   = (w'' - w'/q) n_a n_b + w'/q delta_ab
///   D_abc w  = w''' n_a n_b n_c + a_over_q (delta_ab n_c + delta_ac n_b + delta_bc n_a
///              - 3 n_a n_b n_c)
/// At rho = 0 the third derivatives are set to their symmetric limit 0, which is their value
/// for kernels that are C3 or smoother (and the average over directions for C2 kernels).
template <typename Profile, int Dim, typename S>
void derivative_table(const Vec<Dim, S>& rho, int max_order, std::span<S> out) {
  static_assert(Dim >= 1 && Dim <= 3);
  const int n = n_taylor_terms(Dim, max_order);
  for (int t = 0; t < n; ++t) out[t] = S(0);
  const S q2 = rho.squaredNorm();
  const S q = std::sqrt(q2);
  if (!(q < S(Profile::support))) return;
  const RadialDerivatives<S> d = Profile::template profile<Dim, S>(q);
  out[0] = d.w;
  if (max_order < 1) return;
  for (int a = 0; a < Dim; ++a) out[1 + a] = d.dw_over_q * rho[a];
  if (max_order < 2) return;
  Vec<Dim, S> nrm = Vec<Dim, S>::Zero();
  if (q > S(0)) nrm = rho / q;
  const S a_coef = d.a_over_q * q;  // w'' - w'/q
  int pos = 1 + Dim;
  // Degree 2 in canonical order: pairs (a <= b) ordered as the multi-indices are.
  if constexpr (Dim == 1) {
    out[pos++] = d.d2w;
  } else {
    for (int a = 0; a < Dim; ++a)
      for (int b = a; b < Dim; ++b)
        out[pos++] = a_coef * nrm[a] * nrm[b] + (a == b ? d.dw_over_q : S(0));
  }
  if (max_order < 3) return;
  if (q == S(0)) return;  // symmetric limit: zeros already written
  for (int a = 0; a < Dim; ++a)
    for (int b = a; b < Dim; ++b)
      for (int c = b; c < Dim; ++c) {
        const S nnn = nrm[a] * nrm[b] * nrm[c];
        const S delta_terms = (a == b ? nrm[c] : S(0)) + (a == c ? nrm[b] : S(0)) +
                              (b == c ? nrm[a] : S(0));
        out[pos++] = d.d3w * nnn + d.a_over_q * (delta_terms - S(3) * nnn);
      }
}

}  // namespace kernels

/// A kernel chosen at run time. Copyable, cheap; visit() hands the profile type to templated
/// code so that inner loops are compiled per kernel.
class Kernel {
 public:
  using Variant = std::variant<kernels::CubicSpline, kernels::QuinticSpline,
                               kernels::WendlandC2, kernels::WendlandC4>;

  /// Throws InputError naming the valid kernels when name is unknown.
  static Kernel from_name(std::string_view name);
  static std::vector<std::string> names();

  std::string name() const;
  /// Support radius in units of h (kappa): W vanishes for |r| >= kappa h.
  int support() const;
  /// The kernel is C^smoothness on R^d.
  int smoothness() const;
  /// Interior knots of the profile in units of h (q = 1, 2 for the quintic; none for Wendland).
  std::vector<int> knots() const;

  /// alpha_d h^d: W(r, h) = normalisation / h^d * w(|r|/h).
  template <int Dim, typename S>
  S normalisation() const {
    return std::visit([](auto k) { return decltype(k)::template normalisation<Dim, S>(); },
                      variant_);
  }

  /// Physical kernel value W(r, h).
  template <int Dim, typename S>
  S value(const Vec<Dim, S>& r, S h) const;

  /// Physical derivatives D^t W(r, h) with respect to r (= x_j - x_i) for all |t| <= max_order
  /// in canonical order.
  template <int Dim, typename S>
  std::vector<S> derivatives(const Vec<Dim, S>& r, S h, int max_order) const;

  template <typename F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), variant_);
  }

 private:
  explicit Kernel(Variant v) : variant_(v) {}
  Variant variant_;
};

}  // namespace mfv
