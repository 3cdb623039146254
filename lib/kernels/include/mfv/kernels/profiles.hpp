// Radial kernel profiles: the policy types of the kernels module.
//
// A kernel is W(r, h) = alpha_d / h^d * w(q), q = |r| / h, with compact support q < support.
// Each profile type supplies, for q >= 0, the derivatives of the unnormalised profile w with
// respect to q, plus the two combinations that the Cartesian derivative formulas divide by q:
//   dw_over_q = w'(q) / q,   a_over_q = (w''(q) - w'(q)/q) / q.
// Both are written in closed form so that they stay exact as q -> 0 (no cancellation).
//
// normalisation<Dim, S>() returns alpha_d h^d (so that the integral of W over R^d is 1).
// The constants below are exact rationals (times 1/pi in 2D and 3D); every one of them is
// checked by quadrature in tests/kernels, never trusted because it is printed somewhere.
//
// smoothness: the kernel is C^smoothness as a function on R^d (origin and knots included).
// Moment matching of order k uses kernel derivatives up to order k as test functions and
// requires smoothness >= k.
#pragma once

#include <numbers>

namespace mfv::kernels {

template <typename S>
struct RadialDerivatives {
  S w{}, dw{}, d2w{}, d3w{};
  S dw_over_q{};  ///< w'(q)/q, finite at q = 0
  S a_over_q{};   ///< (w'' - w'/q)/q, finite at q = 0
};

/// Liu & Liu (2003) cubic B-spline, support 2h: 2/3 - q^2 + q^3/2 (q < 1), (2 - q)^3 / 6 (q < 2).
/// C2: its third derivative jumps at q = 0 and q = 1.
struct CubicSpline {
  static constexpr const char* name = "cubic";
  static constexpr int support = 2;
  static constexpr int smoothness = 2;
  static constexpr int n_knots = 1;  ///< interior knots at q = 1, ..., n_knots

  template <int Dim, typename S>
  static constexpr S normalisation() {
    if constexpr (Dim == 1) return S(1);
    else if constexpr (Dim == 2) return S(15) / (S(7) * std::numbers::pi_v<S>);
    else return S(3) / (S(2) * std::numbers::pi_v<S>);
  }

  template <int Dim, typename S>
  static RadialDerivatives<S> profile(S q) {
    RadialDerivatives<S> d;
    if (q < S(1)) {
      d.w = S(2) / S(3) - q * q + q * q * q / S(2);
      d.dw = q * (S(-2) + S(1.5) * q);
      d.d2w = S(-2) + S(3) * q;
      d.d3w = S(3);
      d.dw_over_q = S(-2) + S(1.5) * q;
      d.a_over_q = S(1.5);
    } else if (q < S(2)) {
      const S u = S(2) - q;
      d.w = u * u * u / S(6);
      d.dw = -u * u / S(2);
      d.d2w = u;
      d.d3w = S(-1);
      d.dw_over_q = d.dw / q;
      d.a_over_q = (d.d2w - d.dw_over_q) / q;
    }
    return d;
  }
};

/// Morris (1996) quintic spline, support 3h: (3-q)^5 - 6 (2-q)^5 + 15 (1-q)^5 with the terms
/// switched off beyond q = 1, 2. C4. The 3D constant is 1/(120 pi) (= 3/(360 pi); the widely
/// copied 3/(359 pi) is wrong by 0.28 %).
struct QuinticSpline {
  static constexpr const char* name = "quintic";
  static constexpr int support = 3;
  static constexpr int smoothness = 4;
  static constexpr int n_knots = 2;

  template <int Dim, typename S>
  static constexpr S normalisation() {
    if constexpr (Dim == 1) return S(1) / S(120);
    else if constexpr (Dim == 2) return S(7) / (S(478) * std::numbers::pi_v<S>);
    else return S(1) / (S(120) * std::numbers::pi_v<S>);
  }

  template <int Dim, typename S>
  static RadialDerivatives<S> profile(S q) {
    RadialDerivatives<S> d;
    if (q < S(1)) {
      // Expanded inner piece: 66 - 60 q^2 + 30 q^4 - 10 q^5 (exact near the origin).
      const S q2 = q * q;
      d.w = S(66) + q2 * (S(-60) + q2 * (S(30) - S(10) * q));
      d.dw_over_q = S(-120) + q2 * (S(120) - S(50) * q);
      d.dw = q * d.dw_over_q;
      d.d2w = S(-120) + q2 * (S(360) - S(200) * q);
      d.d3w = q * (S(720) - S(600) * q);
      d.a_over_q = q * (S(240) - S(150) * q);
      return d;
    }
    if (q >= S(3)) return d;
    // Outer pieces: sum of c (k - q)^5 over the active knots k.
    const S knots[3] = {S(3), S(2), S(1)};
    const S coeff[3] = {S(1), S(-6), S(15)};
    for (int t = 0; t < 3; ++t) {
      if (q >= knots[t]) continue;
      const S u = knots[t] - q, u2 = u * u;
      d.w += coeff[t] * u2 * u2 * u;
      d.dw += S(-5) * coeff[t] * u2 * u2;
      d.d2w += S(20) * coeff[t] * u2 * u;
      d.d3w += S(-60) * coeff[t] * u2;
    }
    d.dw_over_q = d.dw / q;
    d.a_over_q = (d.d2w - d.dw_over_q) / q;
    return d;
  }
};

namespace detail {
/// Converts derivatives of psi(s), s = q/2, to derivatives in q. Input: psi, psi', psi'',
/// psi''', psi'/s and (psi'' - psi'/s)/s, all in closed form.
template <typename S>
RadialDerivatives<S> from_half_argument(S psi, S dpsi, S d2psi, S d3psi, S dpsi_over_s,
                                        S apsi_over_s) {
  RadialDerivatives<S> d;
  d.w = psi;
  d.dw = dpsi / S(2);
  d.d2w = d2psi / S(4);
  d.d3w = d3psi / S(8);
  d.dw_over_q = dpsi_over_s / S(4);
  d.a_over_q = apsi_over_s / S(8);
  return d;
}
}  // namespace detail

/// Wendland C2 in the forms of Dehnen & Aly (2012), support 2h (their H = 2h), s = q/2:
/// 1D psi_{2,1} = (1-s)^3 (1+3s); 2D/3D psi_{3,1} = (1-s)^4 (1+4s). C2.
struct WendlandC2 {
  static constexpr const char* name = "wendland-c2";
  static constexpr int support = 2;
  static constexpr int smoothness = 2;
  static constexpr int n_knots = 0;

  template <int Dim, typename S>
  static constexpr S normalisation() {
    if constexpr (Dim == 1) return S(5) / S(8);
    else if constexpr (Dim == 2) return S(7) / (S(4) * std::numbers::pi_v<S>);
    else return S(21) / (S(16) * std::numbers::pi_v<S>);
  }

  template <int Dim, typename S>
  static RadialDerivatives<S> profile(S q) {
    if (q >= S(2)) return {};
    const S s = q / S(2), t = S(1) - s, t2 = t * t;
    if constexpr (Dim == 1) {
      return detail::from_half_argument<S>(t2 * t * (S(1) + S(3) * s), S(-12) * s * t2,
                                           S(-12) * t * (S(1) - S(3) * s),
                                           S(24) * (S(2) - S(3) * s), S(-12) * t2, S(24) * t);
    } else {
      return detail::from_half_argument<S>(t2 * t2 * (S(1) + S(4) * s), S(-20) * s * t2 * t,
                                           S(-20) * t2 * (S(1) - S(4) * s),
                                           S(120) * t * (S(1) - S(2) * s), S(-20) * t2 * t,
                                           S(60) * t2);
    }
  }
};

/// Wendland C4 in the forms of Dehnen & Aly (2012), support 2h, s = q/2:
/// 1D psi_{3,2} = (1-s)^5 (1+5s+8s^2); 2D/3D psi_{4,2} = (1-s)^6 (1+6s+35/3 s^2). C4.
struct WendlandC4 {
  static constexpr const char* name = "wendland-c4";
  static constexpr int support = 2;
  static constexpr int smoothness = 4;
  static constexpr int n_knots = 0;

  template <int Dim, typename S>
  static constexpr S normalisation() {
    if constexpr (Dim == 1) return S(3) / S(4);
    else if constexpr (Dim == 2) return S(9) / (S(4) * std::numbers::pi_v<S>);
    else return S(495) / (S(256) * std::numbers::pi_v<S>);
  }

  template <int Dim, typename S>
  static RadialDerivatives<S> profile(S q) {
    if (q >= S(2)) return {};
    const S s = q / S(2), t = S(1) - s, t2 = t * t, t3 = t2 * t;
    if constexpr (Dim == 1) {
      return detail::from_half_argument<S>(
          t3 * t2 * (S(1) + S(5) * s + S(8) * s * s), S(-14) * s * (S(1) + S(4) * s) * t2 * t2,
          S(-14) * t3 * (S(1) + S(3) * s - S(24) * s * s), S(840) * s * (S(1) - S(2) * s) * t2,
          S(-14) * (S(1) + S(4) * s) * t2 * t2, S(280) * s * t3);
    } else {
      const S c = S(56) / S(3);
      return detail::from_half_argument<S>(
          t3 * t3 * (S(1) + S(6) * s + S(35) / S(3) * s * s),
          -c * s * (S(1) + S(5) * s) * t3 * t2, -c * t2 * t2 * (S(1) + S(4) * s - S(35) * s * s),
          S(560) * s * (S(3) - S(7) * s) * t3, -c * (S(1) + S(5) * s) * t3 * t2,
          S(560) * s * t2 * t2);
    }
  }
};

}  // namespace mfv::kernels
