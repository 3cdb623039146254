// The kernel profiles of the batch loops (Radial), branch-free.
// An internal header of the batch module (lib/batch/src): its definitions have internal linkage
// (an unnamed namespace), as when the module was one translation unit, so that each translation
// unit that includes it compiles and inlines its own copy.
#pragma once

#include "simd.hpp"

#include "mfv/kernels/kernel.hpp"

namespace mfv {

namespace {

// Profiles w(q) and w'(q)/q without branches (selects), the same closed forms as
// mfv/kernels/profiles.hpp; tests/batch/test_batch.cpp compares them at many q. S: a scalar
// (one lane) or, for Scalar = double, VD (vector_lanes); the constants are computed in the
// element type at compile time.
template <typename Profile, int Dim, typename Scalar>
struct Radial;

template <int Dim, typename Scalar>
struct Radial<kernels::CubicSpline, Dim, Scalar> {
  template <typename S>
  [[gnu::always_inline]] static void eval(S q, S inv_q, S& w, S& dwq) {
    using E = typename element<S>::type;
    constexpr E two_thirds = E(2) / E(3), sixth = E(1) / E(6);
    const S u = vmax(S(2) - q, S(0));
    const auto inner = q < S(1);
    w = pick(inner, S(two_thirds) - q * q + q * q * q * S(E(0.5)), u * u * u * S(sixth));
    dwq = pick(inner, S(-2) + S(E(1.5)) * q, S(E(-0.5)) * (u * u) * inv_q);
  }
};

template <int Dim, typename Scalar>
struct Radial<kernels::QuinticSpline, Dim, Scalar> {
  template <typename S>
  [[gnu::always_inline]] static void eval(S q, S inv_q, S& w, S& dwq) {
    const S q2 = q * q;
    const S u3 = vmax(S(3) - q, S(0)), u2 = vmax(S(2) - q, S(0)), u1 = vmax(S(1) - q, S(0));
    const S u3_2 = u3 * u3, u2_2 = u2 * u2, u1_2 = u1 * u1;
    const auto inner = q < S(1);
    w = pick(inner, S(66) + q2 * (S(-60) + q2 * (S(30) - S(10) * q)),
             u3_2 * u3_2 * u3 - S(6) * u2_2 * u2_2 * u2 + S(15) * u1_2 * u1_2 * u1);
    dwq = pick(inner, S(-120) + q2 * (S(120) - S(50) * q),
               (S(-5) * u3_2 * u3_2 + S(30) * u2_2 * u2_2 - S(75) * u1_2 * u1_2) * inv_q);
  }
};

template <int Dim, typename Scalar>
struct Radial<kernels::WendlandC2, Dim, Scalar> {
  template <typename S>
  [[gnu::always_inline]] static void eval(S q, S /*inv_q*/, S& w, S& dwq) {
    using E = typename element<S>::type;
    const S s = q * S(E(0.5)), t = vmax(S(1) - s, S(0)), t2 = t * t;
    if constexpr (Dim == 1) {
      w = t2 * t * (S(1) + S(3) * s);
      dwq = S(-3) * t2;  // -12 t^2 / 4
    } else {
      w = t2 * t2 * (S(1) + S(4) * s);
      dwq = S(-5) * t2 * t;  // -20 t^3 / 4
    }
  }
};

template <int Dim, typename Scalar>
struct Radial<kernels::WendlandC4, Dim, Scalar> {
  template <typename S>
  [[gnu::always_inline]] static void eval(S q, S /*inv_q*/, S& w, S& dwq) {
    using E = typename element<S>::type;
    const S s = q * S(E(0.5)), t = vmax(S(1) - s, S(0)), t2 = t * t, t3 = t2 * t;
    if constexpr (Dim == 1) {
      w = t3 * t2 * (S(1) + S(5) * s + S(8) * s * s);
      dwq = S(E(-3.5)) * (S(1) + S(4) * s) * t2 * t2;  // -14 / 4
    } else {
      constexpr E c = E(56) / E(3) / E(4), c2 = E(35) / E(3);
      w = t3 * t3 * (S(1) + S(6) * s + S(c2) * s * s);
      dwq = S(-c) * (S(1) + S(5) * s) * t3 * t2;
    }
  }
};

}  // namespace

}  // namespace mfv
