// The partial sums of the batch loops (Sums) and one neighbour's or one chunk's contribution to
// them (add_neighbor, add_lanes); the moments they total to (Moments).
// An internal header of the batch module (lib/batch/src): its definitions have internal linkage
// (an unnamed namespace), as when the module was one translation unit, so that each translation
// unit that includes it compiles and inlines its own copy.
#pragma once

#include "simd.hpp"

#include <cmath>
#include <type_traits>
#include <utility>

namespace mfv {

namespace {

/// Number of independent entries of the symmetric Dim x Dim matrix B.
template <int Dim>
constexpr int n_sym = Dim * (Dim + 1) / 2;

/// Calls f(std::integral_constant<int, I>{}) for I = 0, ..., N - 1: a loop whose index is a
/// compile-time constant in its body (see add_lanes() for why).
template <int N, typename F>
[[gnu::always_inline]] inline void static_for(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) { (f(std::integral_constant<int, I>{}), ...); }(
      std::make_integer_sequence<int, N>{});
}

/// The place of the entry (a, c), a <= c, of a symmetric Dim x Dim matrix stored as its upper
/// part row by row (the order of expand_symmetric()).
template <int Dim>
constexpr int sym_index(int a, int c) {
  return a * Dim - a * (a - 1) / 2 + (c - a);
}
template <int Dim>
constexpr bool sym_index_is_row_order() {
  int e = 0;
  for (int a = 0; a < Dim; ++a)
    for (int c = a; c < Dim; ++c)
      if (sym_index<Dim>(a, c) != e++) return false;
  return true;
}
static_assert(sym_index_is_row_order<1>() && sym_index_is_row_order<2>() && sym_index_is_row_order<3>());

/// Partial sums of one particle: S = long double (one lane), or S = VD (vector_lanes lanes). The
/// neighbour counts are integers in both. (Not derived from Moments: with GCC 12 that slows the
/// packed loop, for the same source in the loops.)
template <int Dim, typename S>
struct Sums {
  S s0{}, s1{};
  S g[Dim] = {};
  S b[n_sym<Dim>] = {};
  int icount = 0, isame = 0;
};

/// The moments of one particle (S: long double or double), or of vector_lanes particles in the
/// lanes of a VD.
template <int Dim, typename S>
struct Moments {
  S s0 = 0, s1 = 0, g[Dim] = {}, b[n_sym<Dim>] = {};
};

/// The neighbours in the lanes of a VD chunk: the kernel at r2 = |x_j - x_i|^2 and its terms of
/// the sums, in x - x_i (the totals are scaled by powers of h afterwards). A lane with v = 0
/// adds nothing (no neighbour in it). Flattened: GCC does not inline the simd operators by itself.
/// The sums' arrays are indexed by compile-time constants (static_for): with run-time loop
/// indices GCC 12 keeps every partial sum of the candidate loop in memory (a load, a
/// multiply-add and a store per sum and chunk); with constants they stay in registers, the same
/// operations in the same order (the same bits).
template <typename Radial, int Dim>
[[gnu::always_inline, gnu::flatten]] inline void add_lanes(Sums<Dim, VD>& acc, const VD (&d)[Dim], VD r2, double inv_h2,
                                                           VD v, VD fj, double fi) {
  VD w, dwq;
  const VD q = stdx::sqrt(r2 * inv_h2);
  Radial::eval(q, VD(1) / q, w, dwq);
  const VD vw = v * w, vd = v * dwq, df = fj - fi;
  acc.s0 += vw;
  acc.s1 += vw * fj;
  static_for<Dim>([&](auto a) {
    const VD t = vd * d[a];
    acc.g[a] += t * df;
    static_for<Dim - a>([&](auto c) { acc.b[sym_index<Dim>(a, a + c)] += t * d[a + c]; });
  });
}

/// One neighbour of the scalar loop (long double), with its offset d = x_j - x_i: the sums in
/// rho = d / h.
template <typename Radial, int Dim, typename S>
inline void add_neighbor(Sums<Dim, S>& acc, const S (&d)[Dim], S r2, S inv_h, S v, S fj, S fi) {
  S rho[Dim];
  for (int a = 0; a < Dim; ++a) rho[a] = d[a] * inv_h;
  S w, dwq;
  const S q = std::sqrt(r2) * inv_h;
  Radial::eval(q, S(1) / q, w, dwq);
  const S vw = v * w, vd = v * dwq, df = fj - fi;
  acc.s0 += vw;
  acc.s1 += vw * fj;
  int e = 0;
  for (int a = 0; a < Dim; ++a) {
    const S t = vd * rho[a];
    acc.g[a] += t * df;
    for (int c2 = a; c2 < Dim; ++c2) acc.b[e++] += t * rho[c2];
  }
}

}  // namespace

}  // namespace mfv
