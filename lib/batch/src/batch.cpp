// Batch evaluation of sph, shepard and cspm (see batch.hpp). The double loops are explicit
// std::experimental::simd vectors. This translation unit is compiled with -fno-math-errno
// -fno-trapping-math (and, with MFV_NATIVE, -march=native) so that square roots and selects
// compile to plain instructions; neither flag changes a result (no errno is read, no FP trap is
// enabled).
// GCC 12's AVX-512 intrinsics pass an undefined vector as the unused source of masked operations,
// which -Wmaybe-uninitialized reports once the simd operators are inlined (a false positive of GCC 12);
// the warning is silenced for the intrinsics' text only (included first: Eigen includes them too).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
#if defined(__clang__) && defined(__x86_64__)
#include <immintrin.h>
#endif
#include "mfv/batch/batch.hpp"

#include "mfv/core/error.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <experimental/simd>
#include <limits>
#include <string>
#include <utility>

#include <omp.h>

namespace mfv {

namespace {

enum class Kind { sph, shepard, cspm };

/// Outputs per particle: the value, and the gradient unless shepard (batch_outputs()).
template <Kind K, int Dim>
constexpr std::size_t n_outputs = K == Kind::shepard ? 1 : 1 + Dim;

namespace stdx = std::experimental;

/// Lanes of the double loops: batch_lanes<double> doubles in explicit vectors
/// (std::experimental::simd with vector masks): 8 (one AVX-512 register) where this file is
/// compiled for AVX-512, else 4 (one AVX register; measured the fastest width on AVX2). Long
/// double: one lane (x87 has no vectors; a branch skips the non-neighbours).
constexpr int vector_lanes = batch_lanes<double>;
using VD = stdx::simd<double, stdx::simd_abi::deduce_t<double, vector_lanes>>;
using VI = stdx::simd<int, stdx::simd_abi::deduce_t<int, vector_lanes>>;

/// The element type of a scalar or of VD (the profiles' constants are folded in it).
template <typename S>
struct element {
  using type = S;
};
template <>
struct element<VD> {
  using type = double;
};

template <typename S>
S vmax(S a, S b) {
  return std::max(a, b);
}
// stdx::max for VD, lane by lane where VD is a fixed_size simd (no native vector of vector_lanes
// doubles: aarch64; x86-64 without AVX-512 at 8 lanes or without AVX at 4), with libstdc++'s own
// definition a > b ? a : b (so NaNs and signed zeros go the same way). There GCC 12 at -O3
// miscompiled stdx::max: libstdc++ takes the max per chunk through a lambda, and where that
// lambda is not inlined, ipa-modref summarised it as never reading its first operand, so the
// callers' stores of that operand were deleted (the cubic spline's outer branch added nothing:
// test_batch failed 22,513 checks on aarch64 and 31,274 on generic x86-64 at 8 lanes; reduced to
// 35 lines without simd, right with -fno-ipa-modref, with -O2 and with clang: docs/robustness.md,
// "Other architectures"). Native ABIs (x86-64 with AVX or AVX-512) keep stdx::max: the same
// object code as before, byte for byte. (GCC moved this code's 64-bit halves through MMX
// registers on generic x86-64, without emms: hence -mno-mmx, lib/batch/CMakeLists.txt.)
inline VD vmax(VD a, VD b) {
  if constexpr (std::is_same_v<VD::abi_type, stdx::simd_abi::fixed_size<vector_lanes>>) {
    return VD([&](auto i) {
      const double x = a[i], y = b[i];
      return x > y ? x : y;
    });
  } else {
    return stdx::max(a, b);
  }
}
template <typename S>
S pick(bool m, S a, S b) {
  return m ? a : b;
}
#if defined(__clang__) && defined(__AVX512F__)
// Clang with AVX-512: a select of our own, because libstdc++ 12's masked assignment there does
// not blend: its _S_blend_avx512 (bits/simd_x86.h) reads "#ifdef __clang__ // FIXME: this does
// a boolean choice, not a blend", and every where() assignment left its target unchanged (the
// clang build's batch gave NaN for every double value: the kernel's selects took the outer
// branch at q = 0, and the lanes past the last candidate were not zeroed; test_batch, 85,629
// failures). Here the blend is the intrinsic, on the mask's bits (a one-byte bitmask in this
// ABI; the layout is checked by test_batch and fuzz_neighbors in the clang builds of CI and
// scripts/fuzz.sh); where the types do not fit that, lane by lane (2.8x slower than the
// intrinsic in cspm 2D). GCC keeps libstdc++'s where() (the same text as before, so the same
// code).
#define MFV_SIMD_WHERE_IS_BROKEN 1
// (A template, V = VD, so that the branches not taken are discarded unchecked.)
template <typename V>
[[gnu::always_inline]] inline V blend_bits(const typename V::mask_type& m, V a, V b) {
  using M = typename V::mask_type;
  constexpr bool bits = sizeof(M) == 1 && std::is_trivially_copyable_v<V> && std::is_trivially_copyable_v<M>;
  if constexpr (bits && sizeof(V) == sizeof(__m512d)) {
    return std::bit_cast<V>(
        _mm512_mask_blend_pd(std::bit_cast<__mmask8>(m), std::bit_cast<__m512d>(b), std::bit_cast<__m512d>(a)));
#if defined(__AVX512VL__)
  } else if constexpr (bits && sizeof(V) == sizeof(__m256d)) {
    return std::bit_cast<V>(
        _mm256_mask_blend_pd(std::bit_cast<__mmask8>(m), std::bit_cast<__m256d>(b), std::bit_cast<__m256d>(a)));
#endif
  } else {
    return V([&](auto i) { return m[i] ? double(a[i]) : double(b[i]); });
  }
}
inline VD pick(const VD::mask_type& m, VD a, VD b) { return blend_bits<VD>(m, a, b); }
#else
inline VD pick(const VD::mask_type& m, VD a, VD b) {
  stdx::where(m, b) = a;
  return b;
}
#endif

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
/// neighbour counts are integers in both. (Not derived from Moments: that cost the packed loop
/// 6-15 % on GCC 12, for the same source in the loops.)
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
/// indices GCC 12 kept every partial sum of the candidate loop in memory (a load, a multiply-add
/// and a store per sum and chunk); with constants they stay in registers, the same operations
/// in the same order (the same bits): cspm 2D double 58.5 -> 55.2 ms, 3D 317-321 -> 302-303 ms
/// (1e6 particles, one thread, alternated; docs/performance.md, "2026-12-21, fourth session").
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

inline VD load(const double* p) { return VD(p, stdx::element_aligned); }

/// d * d rounded to double on its own, before it is summed into |x_j - x_i|^2: GCC's C++
/// default is -ffp-contract=fast, and with the FMA of -march=native it fused r2 += d * d into one
/// multiply-add, so that r2 was not find_neighbors' sum of rounded squares and a pair at
/// r2 = radius^2 exactly became a neighbour (found by tests/fuzz/fuzz_neighbors.cpp). The empty
/// asm makes the product an opaque value GCC cannot fuse; on x86 it emits no instruction. x86
/// without FMA: nothing can be fused and nothing is needed. Other targets (aarch64, ppc64le)
/// have FMA in their base instruction set: there the product goes through memory (correct on
/// any GCC target, slower; run on aarch64 under qemu by scripts/cross-aarch64.sh).
// (A template, V = VD, so that the branch not taken is discarded unchecked.)
template <typename V>
[[gnu::always_inline]] inline V rounded_square(V d) {
  const V s = d * d;
#if defined(__GNUC__) && defined(__x86_64__) && defined(__FMA__)
#if defined(__AVX512F__)
  if constexpr (sizeof(V) == sizeof(__m512d)) {
    auto r = std::bit_cast<__m512d>(s);
    asm("" : "+v"(r));
    return std::bit_cast<V>(r);
  }
#endif
  struct Parts {
    __m256d p[sizeof(V) / sizeof(__m256d)];
  };
  if constexpr (std::is_trivially_copyable_v<V> && sizeof(V) == sizeof(Parts)) {
    auto r = std::bit_cast<Parts>(s);
    for (auto& part : r.p) asm("" : "+x"(part));
    return std::bit_cast<V>(r);
  } else {
    // (eight lanes without AVX-512: a fixed_size simd, not bit-castable) through memory
    alignas(64) double buf[vector_lanes];
    s.copy_to(buf, stdx::vector_aligned);
    asm("" : : "r"(buf) : "memory");
    return V(buf, stdx::vector_aligned);
  }
#elif defined(__GNUC__) && !defined(__x86_64__) && !defined(__i386__)
  alignas(64) double buf[vector_lanes];
  s.copy_to(buf, stdx::vector_aligned);
  asm("" : : "r"(buf) : "memory");
  return V(buf, stdx::vector_aligned);
#else
  return s;
#endif
}

/// Accumulates the candidates at sorted positions [begin, end) into the sums.
template <typename Radial, int Dim, typename S>
[[gnu::flatten]] inline void accumulate(const S* const* x, const double* const* xd, const S* vol, const S* f,
                                        const int* side, std::size_t begin, std::size_t end, const S* xi,
                                        const double* xid, S fi, int si, S inv_h, S r2_max, double r2_max_d,
                                        Sums<Dim, std::conditional_t<std::is_same_v<S, double>, VD, S>>& acc) {
  if constexpr (!std::is_same_v<S, double>) {
    // Long double: a branch-free prefilter in double (coordinates relative to the box corner,
    // xd) keeps the candidates within radius + slack, then the exact test in the scalar.
    std::size_t kept[256];
    for (std::size_t chunk = begin; chunk < end; chunk += 256) {
      const std::size_t stop = std::min(end, chunk + 256);
      std::size_t m = 0;
      for (std::size_t p = chunk; p < stop; ++p) {
        double r2d = 0;
        for (int a = 0; a < Dim; ++a) {
          const double da = xd[a][p] - xid[a];
          r2d += da * da;
        }
        kept[m] = p;
        m += r2d < r2_max_d ? 1 : 0;
      }
      for (std::size_t c = 0; c < m; ++c) {
        const std::size_t p = kept[c];
        S d[Dim], r2 = 0;
        for (int a = 0; a < Dim; ++a) {
          d[a] = x[a][p] - xi[a];
          r2 += d[a] * d[a];
        }
        if (!(r2 < r2_max)) continue;
        add_neighbor<Radial>(acc, d, r2, inv_h, vol[p], f[p], fi);
        ++acc.icount;
        acc.isame += side[p] == si ? 1 : 0;
      }
    }
  } else {
    // Chunks of vector_lanes candidates (the arrays are padded past the last particle); the lanes
    // past `end` or at |x_j - x_i| >= radius carry a zero volume.
    const double inv_h2 = inv_h * inv_h;
    const VD lane([](int l) { return double(l); });
    for (std::size_t k = begin; k < end; k += vector_lanes) {
      VD d[Dim], r2 = 0;
      for (int a = 0; a < Dim; ++a) {
        d[a] = load(x[a] + k) - xi[a];
        r2 += rounded_square(d[a]);
      }
      const auto in = (lane < double(end - k)) && (r2 < r2_max);
      // A chunk with no neighbour in it skips the square roots and divisions.
      if (stdx::none_of(in)) continue;
      // The lanes without a neighbour get V = 0 and f = f_i: they add exact zeros whatever the
      // candidate's values (an f_j - f_i that overflows would otherwise give 0 * inf = NaN).
      VD v = load(vol + k), fj = load(f + k);
#ifdef MFV_SIMD_WHERE_IS_BROKEN
      v = pick(in, v, VD(0.0));
      fj = pick(in, fj, VD(fi));
#else
      stdx::where(!in, v) = 0.0;
      stdx::where(!in, fj) = fi;
#endif
      add_lanes<Radial>(acc, d, r2, inv_h2, v, fj, fi);
      acc.icount += stdx::popcount(in);
      const VD sides = stdx::static_simd_cast<VD>(VI(side + k, stdx::element_aligned));
      acc.isame += stdx::popcount(in && (sides == double(si)));
    }
  }
}

/// The lane sums of up to vector_lanes particles reduced at once: lane p of the result is
/// particle p's lanes added in a fixed order (the same pairs on every machine with the same
/// lanes, at any thread count), get(p) giving particle p's vector; the lanes from n on repeat
/// particle 0 (their results are not used). 4 lanes: (l0 + l1) + (l2 + l3). 8 lanes: the halves
/// first, h_q = l_q + l_(q+4), then the same on h; the 4 x 4 reduction is a transpose in four
/// shuffles, in GCC's generic vectors (SSE pairs without AVX).
using V4 = double __attribute__((vector_size(32)));
// By reference: a 32-byte vector passed or returned by value changes the ABI without AVX
// (GCC's -Wpsabi, an error with MFV_WERROR when MFV_NATIVE is off).
inline void reduce4(const V4& v0, const V4& v1, const V4& v2, const V4& v3, V4& r) {
  const V4 h01 = __builtin_shufflevector(v0, v1, 0, 4, 2, 6) + __builtin_shufflevector(v0, v1, 1, 5, 3, 7);
  const V4 h23 = __builtin_shufflevector(v2, v3, 0, 4, 2, 6) + __builtin_shufflevector(v2, v3, 1, 5, 3, 7);
  r = __builtin_shufflevector(h01, h23, 0, 1, 4, 5) + __builtin_shufflevector(h01, h23, 2, 3, 6, 7);
}

/// GCC's vector of N doubles (4 or 8).
template <int N>
struct DoubleVector;
template <>
struct DoubleVector<4> {
  using type = V4;
};
template <>
struct DoubleVector<8> {
  using type = double __attribute__((vector_size(64)));
};

// Lanes: a template parameter so that the branch for the other width is discarded unchecked
// (clang checks the non-dependent statements of a discarded if constexpr branch, GCC does not:
// the clang build of scripts/fuzz.sh failed on the version with vector_lanes).
template <typename Get, int Lanes = vector_lanes>
inline VD reduce_lanes(int n, Get get) {
  static_assert(Lanes == 4 || Lanes == 8);
  static_assert(sizeof(VD) == Lanes * sizeof(double));
  // h[p]: particle p's lanes folded to four, by the halves' sum with eight lanes.
  using VN = typename DoubleVector<Lanes>::type;
  V4 h[Lanes];
  for (int p = 0; p < Lanes; ++p) {
    VN a;
    std::memcpy(&a, &get(p < n ? p : 0), sizeof a);
    if constexpr (Lanes == 4)
      h[p] = a;
    else
      h[p] = __builtin_shufflevector(a, a, 0, 1, 2, 3) + __builtin_shufflevector(a, a, 4, 5, 6, 7);
  }
  V4 r[Lanes / 4];
  for (int g = 0; g < Lanes / 4; ++g) reduce4(h[4 * g], h[4 * g + 1], h[4 * g + 2], h[4 * g + 3], r[g]);
  // Joined in registers: storing the two halves and loading them as one 64-byte vector measured
  // 2-3 % slower (presumably a failed store forwarding).
  VN out;
  if constexpr (Lanes == 4)
    out = r[0];
  else
    out = __builtin_shufflevector(r[0], r[1], 0, 1, 2, 3, 4, 5, 6, 7);
  alignas(64) double buf[Lanes];
  std::memcpy(buf, &out, sizeof out);
  return VD(buf, stdx::vector_aligned);
}

template <typename S>
S vabs(S a) {
  return std::abs(a);
}
inline VD vabs(VD a) { return stdx::abs(a); }
template <typename S>
bool visfinite(S a) {
  return std::isfinite(a);
}
inline VD::mask_type visfinite(VD a) { return stdx::isfinite(a); }

/// The full Dim x Dim matrix of the symmetric B from its n_sym entries b (row by row, upper part).
template <int Dim, typename S>
void expand_symmetric(const S (&b)[n_sym<Dim>], S (&m)[Dim][Dim]) {
  int e = 0;
  for (int a = 0; a < Dim; ++a)
    for (int c = a; c < Dim; ++c) m[a][c] = m[c][a] = b[e++];
}

/// The closed-form inverse of the symmetric gradient matrix B (its n_sym entries b) and its
/// 1-norm condition number |B|_1 |B^-1|_1 (S: a scalar, or VD for vector_lanes particles with
/// the same operations in each lane).
template <int Dim, typename S>
S invert_gradient_matrix(const S (&b)[n_sym<Dim>], S (&inv)[Dim][Dim], S& det) {
  S m[Dim][Dim];
  expand_symmetric<Dim>(b, m);
  // One division, by det, then products: the divider is the slowest unit in the finish (2D
  // double: 4 divisions by det -> 1; with Shepard's and the 1/h below, 8 -> 2 per particle).
  if constexpr (Dim == 1) {
    det = m[0][0];
    inv[0][0] = S(1) / det;
  } else if constexpr (Dim == 2) {
    det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const S inv_det = S(1) / det;
    inv[0][0] = m[1][1] * inv_det;
    inv[1][1] = m[0][0] * inv_det;
    inv[0][1] = -m[0][1] * inv_det;
    inv[1][0] = -m[1][0] * inv_det;
  } else {
    S cof[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        cof[r][c] = m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1];
      }
    det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    const S inv_det = S(1) / det;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inv[r][c] = cof[c][r] * inv_det;
  }
  S norm = 0, inv_norm = 0;
  for (int c = 0; c < Dim; ++c) {
    S col = 0, icol = 0;
    for (int r = 0; r < Dim; ++r) {
      col += vabs(m[r][c]);
      icol += vabs(inv[r][c]);
    }
    norm = vmax(norm, col);
    inv_norm = vmax(inv_norm, icol);
  }
  return norm * inv_norm;
}

/// ||I - X B||_1 for a computed inverse X of the symmetric B (its n_sym entries b). Below 1/2 it
/// certifies that B is invertible and that |B^-1|_1 <= |X|_1 / (1 - 1/2) (B^-1 = (X B)^-1 X), so
/// the condition number from X is within a factor 2 of the true one, up to the product's own
/// rounding (about Dim eps cond: 1e-7 at the default cond_max). The closed form alone is no
/// such certificate: for a rank-1 B (3D, all neighbours on a line through x_i) the rounded cofactors and determinant
/// are noise of the same order, and X can look well conditioned (cond 4e2-4e4 on a line of
/// particles, where evaluate()'s rank-revealing LU reports singular).
template <int Dim, typename S>
S inverse_residual(const S (&b)[n_sym<Dim>], const S (&inv)[Dim][Dim]) {
  S m[Dim][Dim];
  expand_symmetric<Dim>(b, m);
  S norm = 0;
  for (int c = 0; c < Dim; ++c) {
    S col = 0;
    for (int r = 0; r < Dim; ++r) {
      S xb = 0;
      for (int k = 0; k < Dim; ++k) xb += inv[r][k] * m[k][c];
      col += vabs(S(r == c ? 1 : 0) - xb);
    }
    norm = vmax(norm, col);
  }
  return norm;
}

/// y = B^-1 g.
template <int Dim, typename S>
void apply_inverse(const S (&inv)[Dim][Dim], const S (&g)[Dim], S (&y)[Dim]) {
  for (int r = 0; r < Dim; ++r) {
    y[r] = 0;
    for (int c = 0; c < Dim; ++c) y[r] += inv[r][c] * g[c];
  }
}

/// The truth values of S: bool for a scalar, a vector mask for VD.
template <typename S>
using Mask = decltype(S() < S());

/// What the moments give (S: one particle in a scalar, or vector_lanes particles in VD, with the
/// same operations in each lane): the outputs, the largest condition number of the systems
/// solved (1 for sph; +inf where a system is singular, as evaluate() reports it) and whether one
/// was singular. The moments are in rho = (x_j - x_i) / h; `count` is the neighbour count.
template <int Dim, typename S>
struct Solved {
  S out[1 + Dim] = {};
  S cond = S(1);
  Mask<S> singular = Mask<S>(false);
};

template <Kind K, int Dim, typename S, typename E>
Solved<Dim, S> solve(const Moments<Dim, S>& m, S count, E w_scale, E h) {
  constexpr E inf = std::numeric_limits<E>::infinity();
  Solved<Dim, S> r;
  const E inv_h = E(1) / h;  // a scalar: once per queue
  if constexpr (K == Kind::sph) {
    r.out[0] = m.s1 * w_scale;
    for (int a = 0; a < Dim; ++a) r.out[1 + a] = -m.g[a] * (w_scale * inv_h);
  } else {
    // Shepard: the 1 x 1 moment system sum V w (its condition number |m| |1/m|).
    const auto ok = (m.s0 != S(0)) && visfinite(m.s0);
    const S inv_s0 = S(1) / m.s0;
    r.cond = pick(ok, vabs(m.s0) * vabs(inv_s0), S(inf));
    r.out[0] = m.s1 * inv_s0;
    r.singular = !ok;
    if constexpr (K == Kind::cspm) {
      // The gradient system B y = g by its closed-form inverse: singular with fewer than Dim
      // neighbours, a zero determinant, cond > 1 / (eps Dim) (or not finite), or an inverse
      // that its residual does not certify (inverse_residual()).
      S inv[Dim][Dim], det, y[Dim];
      const S cond_g = invert_gradient_matrix<Dim>(m.b, inv, det);
      const auto ok_g = (count >= S(Dim)) && (det != S(0)) && visfinite(cond_g) &&
                        (cond_g * S(std::numeric_limits<E>::epsilon()) * S(Dim) < S(1)) &&
                        (inverse_residual<Dim>(m.b, inv) <= S(E(0.5)));
      apply_inverse<Dim>(inv, m.g, y);
      for (int a = 0; a < Dim; ++a) r.out[1 + a] = y[a] * inv_h;
      r.cond = vmax(r.cond, pick(ok_g, cond_g, S(inf)));
      r.singular = r.singular || !ok_g;
    }
  }
  return r;
}

/// The lanes of v stored at dst (L values; aligned for a vector), or the scalar itself.
template <typename S, typename E>
void store_lanes(const S& v, E* dst) {
  if constexpr (std::is_same_v<S, E>) *dst = v;
  else v.copy_to(dst, stdx::vector_aligned);
}

/// Finishes particles from their totals, batch_lanes<E> at a time: consecutive targets are
/// queued, and a full queue (or the rest, at flush()) is solved in the lanes with solve(),
/// then each particle concluded. Which particles share the lanes depends only on the input
/// (consecutive targets of one row or block), never on the thread count; the lanes do not
/// interact, so a particle's bits do not depend on its neighbours in the queue either.
template <Kind K, int Dim, typename E>
class FinishQueue {
  static constexpr int L = batch_lanes<E>;
  using S = std::conditional_t<(L > 1), VD, E>;

 public:
  FinishQueue(E w_scale, E h, E cond_max, std::size_t n_out)
      : w_scale_(w_scale), h_(h), cond_max_(cond_max), n_out_(n_out) {}
  /// Queues a particle's sums (S: its vector lanes in double, the scalar sums in long double).
  void push(const Sums<Dim, S>& acc, E* out, Diagnostics<E>* diag) {
    acc_[n_] = acc;
    out_[n_] = out;
    diag_[n_] = diag;
    if (++n_ == L) run();
  }
  void flush() {
    if (n_ > 0) run();
  }

 private:
  // Out of line: inlined into the row loop it made GCC compile the candidate loop worse (the
  // batch cspm 2D double at 3.4 instead of 6.1 M/s once the residual test was added).
  [[gnu::noinline]] void run() {
    Moments<Dim, S> m;
    S count;
    if constexpr (L == 1) {
      const Sums<Dim, S>& a = acc_[0];  // the scalar loops sum in rho already
      m.s0 = a.s0;
      m.s1 = a.s1;
      for (int c = 0; c < Dim; ++c) m.g[c] = a.g[c];
      for (int e = 0; e < n_sym<Dim>; ++e) m.b[e] = a.b[e];
      count = E(a.icount);
    } else {
      const E inv_h = E(1) / h_;
      const auto sum = [&](auto member) { return reduce_lanes(n_, [&](int p) -> const VD& { return member(acc_[p]); }); };
      m.s0 = sum([](const Sums<Dim, S>& a) -> const VD& { return a.s0; });
      m.s1 = sum([](const Sums<Dim, S>& a) -> const VD& { return a.s1; });
      // The vector lanes sum in x_j - x_i: rescaled to rho here.
      for (int c = 0; c < Dim; ++c) m.g[c] = sum([c](const Sums<Dim, S>& a) -> const VD& { return a.g[c]; }) * inv_h;
      for (int e = 0; e < n_sym<Dim>; ++e)
        m.b[e] = sum([e](const Sums<Dim, S>& a) -> const VD& { return a.b[e]; }) * (inv_h * inv_h);
      count = S([&](int l) { return E(acc_[l < n_ ? l : 0].icount); });
    }
    conclude(solve<K, Dim>(m, count, w_scale_, h_));
    n_ = 0;
  }

  /// Each queued particle's status, outputs (NaN unless ok) and diagnostics: the statuses of
  /// classify() (singular, ill-conditioned above cond_max, ok), then singular for an ok particle
  /// with a non-finite output, decided for all lanes at once as selects and stored once per
  /// vector (cspm 2D double, 1e6 particles, one thread, 8 lanes: 69 -> 65 ms against deciding
  /// lane by lane, alternated 8 times); with one lane (long double) S is the scalar.
  /// tests/batch/test_batch.cpp checks every status and value against evaluate().
  void conclude(const Solved<Dim, S>& r) {
    using M = Mask<S>;
    constexpr E nan = std::numeric_limits<E>::quiet_NaN();
    M finite(true);
    for (std::size_t c = 0; c < n_out_; ++c) finite = finite && visfinite(r.out[c]);
    const M singular = r.singular || !visfinite(r.cond);
    const M ill = !singular && (r.cond > S(cond_max_));
    const M ok = !singular && !ill && finite;
    alignas(64) E value[1 + Dim][L], cond[L], status[L];
    for (std::size_t c = 0; c < n_out_; ++c) store_lanes(pick(ok, r.out[c], S(nan)), value[c]);
    store_lanes(r.cond, cond);
    store_lanes(pick(ok, S(E(SolveStatus::ok)), pick(ill, S(E(SolveStatus::ill_conditioned)), S(E(SolveStatus::singular)))),
                status);
    for (int l = 0; l < n_; ++l) {
      for (std::size_t c = 0; c < n_out_; ++c) out_[l][c] = value[c][l];
      Diagnostics<E>& d = *diag_[l];
      d.n_neighbors = acc_[l].icount;
      d.n_same_side = acc_[l].isame;
      d.cond = cond[l];
      d.status = static_cast<SolveStatus>(static_cast<int>(status[l]));
      d.n_unknowns = K == Kind::sph ? 0 : K == Kind::cspm ? Dim : 1;
      d.n_used = K == Kind::sph ? 0 : acc_[l].icount;
      d.fallback = 0;
    }
  }

  Sums<Dim, S> acc_[L];
  E* out_[L] = {};
  Diagnostics<E>* diag_[L] = {};
  int n_ = 0;
  E w_scale_, h_, cond_max_;
  std::size_t n_out_;
};

template <Kind K, typename Radial, int Dim, typename S>
void run(const BatchGrid<Dim, S>& grid, const std::vector<S>& f_sorted, S normalisation, S h, S cond_max, int threads,
         Evaluation<Dim, S>& ev) {
  constexpr int L = batch_lanes<S>;
  // (a constant: the copy of each particle's outputs from the buffer below is then a few moves;
  // with the count at run time the shuffled 2D double evaluation took 1.5-2 % longer)
  constexpr std::size_t n_out = n_outputs<K, Dim>;
  if (ev.outputs.size() != n_out) throw std::logic_error("batch evaluation: the outputs are not batch_outputs()");
  const S inv_h = S(1) / h, r2_max = grid.radius() * grid.radius();
  const S w_scale = normalisation / std::pow(h, Dim);
  const S* x[Dim];
  const double* xd[Dim];
  for (int a = 0; a < Dim; ++a) {
    x[a] = grid.x(a).data();
    xd[a] = grid.x_double(a).data();
  }
  const double r2_max_d = grid.prefilter_radius() * grid.prefilter_radius();
  const S* vol = grid.volume().data();
  const S* f = f_sorted.data();
  const int* side = grid.side().data();
  const auto order = grid.order();
  const int n_threads = threads > 0 ? threads : omp_get_max_threads();
  // Targets row by row (a row of cells: all x at one y, z), in ascending x; the candidates in
  // each adjacent row are the window |x_j - x_i| < W of that row (W: the radius plus a slack
  // covering the rounding of the comparison), found by two pointers that only move forward.
  const auto& rows = grid.rows();
  const double* xw = grid.x_window();
  const double window = grid.window_radius();
  const auto n_rows = static_cast<long>(rows.size());
  // Each row is finished block by block. Where the caller's numbering puts a block's targets
  // far apart in ev (a lattice numbered x-major, as bench/pysph_compare.py numbers it, or
  // shuffled particles), finishing straight into ev scattered the stores through the evaluation
  // loop and cost the 2D double evaluation 22 % (x-major) and 43 % (shuffled): such a block is
  // finished into a buffer of the thread (it stays in L2) and copied to ev in a loop of its own.
  // Where the targets' places lie within direct_span of each other (a few sequential streams,
  // as for a lattice numbered along x in rows of up to a few thousand), the block is finished
  // straight into ev: through the buffer it cost 3 % more there (the copy's writes no longer
  // overlap the arithmetic). docs/performance.md, "2026-12-21, third session". The same bits
  // either way. block: a multiple of the lanes, so that the queue is empty after a full block.
  constexpr std::size_t block = 2048, direct_span = 8 * block;
  static_assert(block % static_cast<std::size_t>(L) == 0);
  std::size_t longest = 0;
  for (const auto& row : rows) longest = std::max(longest, row.end - row.begin);
  const std::size_t buffered = std::min(longest, block);
  // (allocated here: an allocation that throws inside the parallel region would terminate)
  std::vector<S> buffer_values(static_cast<std::size_t>(n_threads) * buffered * n_out);
  std::vector<Diagnostics<S>> buffer_diagnostics(static_cast<std::size_t>(n_threads) * buffered);
#pragma omp parallel num_threads(n_threads)
  {
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    S* const block_values = buffer_values.data() + thread * buffered * n_out;
    Diagnostics<S>* const block_diagnostics = buffer_diagnostics.data() + thread * buffered;
#pragma omp for schedule(dynamic, 1)
    for (long rr = 0; rr < n_rows; ++rr) {
      const auto& row = rows[static_cast<std::size_t>(rr)];
      constexpr int max_rows = Dim == 1 ? 1 : Dim == 2 ? 3 : 9;
      std::size_t lo[max_rows] = {}, hi[max_rows] = {}, end_of[max_rows] = {};
      int n_cand = 0;
      const long long z0 = Dim > 2 ? -1 : 0, y0 = Dim > 1 ? -1 : 0;
      for (long long dz = z0; dz <= -z0; ++dz)
        for (long long dy = y0; dy <= -y0; ++dy) {
          const auto [b, e] = grid.cells().row(row.y + dy, row.z + dz);
          if (b >= e) continue;
          lo[n_cand] = hi[n_cand] = b;
          end_of[n_cand++] = e;
        }
      FinishQueue<K, Dim, S> queue(w_scale, h, cond_max, n_out);
      for (std::size_t first = row.begin; first < row.end; first += block) {
        const std::size_t last = std::min(row.end, first + block);
        Index lowest = order[first], highest = order[first];
        for (std::size_t p = first + 1; p < last; ++p) {
          lowest = std::min(lowest, order[p]);
          highest = std::max(highest, order[p]);
        }
        const bool direct = highest - lowest < direct_span;
        for (std::size_t p = first; p < last; ++p) {
          S xi[Dim];
          double xid[Dim] = {};
          for (int a = 0; a < Dim; ++a) {
            xi[a] = x[a][p];
            if constexpr (L == 1) xid[a] = xd[a][p];
          }
          const double left = xw[p] - window, right = xw[p] + window;
          Sums<Dim, std::conditional_t<L == 1, S, VD>> acc;
          for (int k = 0; k < n_cand; ++k) {
            while (lo[k] < end_of[k] && !(xw[lo[k]] > left)) ++lo[k];
            if (hi[k] < lo[k]) hi[k] = lo[k];
            while (hi[k] < end_of[k] && xw[hi[k]] < right) ++hi[k];
            if (lo[k] < hi[k])
              accumulate<Radial, Dim, S>(x, xd, vol, f, side, lo[k], hi[k], xi, xid, f[p], side[p], inv_h, r2_max, r2_max_d,
                                         acc);
          }
          const std::size_t q = p - first, i = order[p];
          if (direct)
            queue.push(acc, ev.values.data() + i * n_out, &ev.diagnostics[i]);
          else
            queue.push(acc, block_values + q * n_out, block_diagnostics + q);
        }
        queue.flush();
        if (direct) continue;
        // The places 32 targets ahead prefetched for writing: the x-major lattice's copy touches
        // a new cache line of ev for every second or third target, and without the prefetch
        // those misses were taken one after the other (2D double x-major 57.2-57.3 -> 54.7-55.4
        // ms; 16 and 64 ahead measured the same, shuffled within the noise; docs/performance.md,
        // "2026-12-21, fourth session"). A prefetch inside the evaluation loop instead was slower
        // (shuffled 68 -> 104 ms: it competes with the candidates' loads).
        constexpr std::size_t ahead = 32;
        for (std::size_t p = first; p < last; ++p) {
          if (p + ahead < last) {
            const std::size_t next = order[p + ahead];
            __builtin_prefetch(ev.values.data() + next * n_out, 1, 3);
            __builtin_prefetch(&ev.diagnostics[next], 1, 3);
          }
          const std::size_t i = order[p], q = p - first;
          std::copy_n(block_values + q * n_out, n_out, ev.values.data() + i * n_out);
          ev.diagnostics[i] = block_diagnostics[q];
        }
      }
    }
  }
}

/// The batch cspm's arithmetic on packed neighbours (PackedNeighbors): the lane loop of
/// accumulate() without its distance test, then the same totals and finish().
template <typename Radial, int Dim, typename S>
void run_packed(const PackedNeighbors<Dim, S>& pk, S normalisation, S h, S cond_max, int threads,
                Evaluation<Dim, S>& ev) {
  constexpr int L = batch_lanes<S>;
  const std::size_t n_out = ev.outputs.size();
  const S inv_h = S(1) / h, inv_h2 = inv_h * inv_h;
  const S w_scale = normalisation / std::pow(h, Dim);
  const S* d[Dim];
  for (int a = 0; a < Dim; ++a) d[a] = pk.d[static_cast<std::size_t>(a)].data();
  const S* vol = pk.volume.data();
  const S* f = pk.f.data();
  const std::size_t n = pk.targets.size();
  // Blocks of L consecutive targets (one finish queue each in double): the same groups for
  // any thread count.
  const auto n_blocks = static_cast<long>((n + L - 1) / L);
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long block = 0; block < n_blocks; ++block) {
    FinishQueue<Kind::cspm, Dim, S> queue(w_scale, h, cond_max, n_out);
    const auto first = static_cast<std::size_t>(block) * L;
    for (std::size_t t = first; t < std::min(n, first + L); ++t) {
      Sums<Dim, std::conditional_t<L == 1, S, VD>> acc;
      const S fi = pk.f_target[t];
      for (std::size_t k = pk.offsets[t]; k < pk.offsets[t + 1]; k += L) {
        if constexpr (L == 1) {
          S dk[Dim], r2 = 0;
          for (int a = 0; a < Dim; ++a) {
            dk[a] = d[a][k];
            r2 += dk[a] * dk[a];
          }
          add_neighbor<Radial>(acc, dk, r2, inv_h, vol[k], f[k], fi);
        } else {
          VD dl[Dim], r2 = 0;
          for (int a = 0; a < Dim; ++a) {
            dl[a] = load(d[a] + k);
            r2 += dl[a] * dl[a];
          }
          add_lanes<Radial>(acc, dl, r2, inv_h2, load(vol + k), load(f + k), fi);
        }
      }
      acc.icount = pk.n_neighbors[t];
      acc.isame = pk.n_same_side[t];
      queue.push(acc, ev.values.data() + t * n_out, &ev.diagnostics[t]);
    }
    queue.flush();
  }
}

template <int Dim>
std::vector<MultiIndex<Dim>> batch_outputs(Kind k) {
  auto b = taylor_basis<Dim>(1);
  if (k == Kind::shepard) b.resize(n_outputs<Kind::shepard, Dim>);
  return b;
}

}  // namespace

bool batch_supports(std::string_view scheme) { return scheme == "sph" || scheme == "shepard" || scheme == "cspm"; }

template <int Dim, typename Scalar>
BatchGrid<Dim, Scalar>::BatchGrid(const ParticleSet<Dim, Scalar>& particles, Scalar radius)
    : radius_(radius), grid_(std::span<const Vec<Dim, Scalar>>(particles.positions), radius) {
  copy(particles);
}

template <int Dim, typename Scalar>
void BatchGrid<Dim, Scalar>::rebuild(const ParticleSet<Dim, Scalar>& particles, Scalar radius) {
  radius_ = radius;
  grid_.rebuild(std::span<const Vec<Dim, Scalar>>(particles.positions), radius);
  copy(particles);
}

template <int Dim, typename Scalar>
void BatchGrid<Dim, Scalar>::copy(const ParticleSet<Dim, Scalar>& particles) {
  const std::size_t n = particles.size();
  const auto order = grid_.order();
  const std::size_t padded = n + static_cast<std::size_t>(batch_lanes<Scalar>);
  const Vec<Dim, Scalar>& lo = grid_.lower();
  const Vec<Dim, Scalar>& hi = grid_.upper();
  std::array<Scalar*, Dim> xs;
  for (int a = 0; a < Dim; ++a) {
    auto& xa = x_[static_cast<std::size_t>(a)];
    xa.resize(padded);
    std::fill(xa.begin() + static_cast<std::ptrdiff_t>(n), xa.end(), Scalar(0));
    xs[static_cast<std::size_t>(a)] = xa.data();
  }
  // One pass for all axes and the volumes and sides (each particle's data read once).
  volume_.resize(padded);
  side_.resize(padded);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) {
    // The particles `ahead` places ahead prefetched: in a numbering far from cell order (x-major,
    // as PySPH's lattice) every gather is a cache and TLB miss, taken one after the other
    // without it. 2D double grid build at 1e6, one thread, A/B in one process: 9.80 -> 8.16 ns
    // per particle x-major (16 / 32 / 64 / 256 ahead: 0.97 / 0.89 / 0.86 / 0.88 of the time,
    // 128: 0.84), 0.94 on the lattice's own numbering, 0.97 perturbed, 0.88 in 3D.
    constexpr std::size_t ahead = 128;
    if (p + ahead < n) {
      const Index ia = order[p + ahead];
      __builtin_prefetch(&particles.positions[ia], 0, 3);
      __builtin_prefetch(&particles.volumes[ia], 0, 3);
      __builtin_prefetch(&particles.sides[ia], 0, 3);
    }
    const Index i = order[p];
    const auto& xi = particles.positions[i];
    for (int a = 0; a < Dim; ++a) xs[static_cast<std::size_t>(a)][p] = xi[a];
    volume_[p] = particles.volumes[i];
    side_[p] = particles.sides[i];
  }
  std::fill(volume_.begin() + static_cast<std::ptrdiff_t>(n), volume_.end(), Scalar(0));
  std::fill(side_.begin() + static_cast<std::ptrdiff_t>(n), side_.end(), 0);
  // Wider scalars: the prefilter's and the windows' copies are (x - lo) 2^-k in double, with
  // 2^k the radius's binade; bypassed (copies all 0, every candidate of a row to the exact
  // test) where prefilter_scale() says so (neighbor_lists.hpp).
  Scalar scale = 1;
  bool bypass = false;
  if constexpr (!std::is_same_v<Scalar, double>) {
    scale = prefilter_scale<Dim, Scalar>(radius_, lo, hi);
    bypass = scale == 0;
    for (int a = 0; a < Dim; ++a) {
      const auto& xa = x_[static_cast<std::size_t>(a)];
      auto& xda = xd_[static_cast<std::size_t>(a)];
      xda.assign(padded, 0.0);
      if (!bypass) {
#pragma omp parallel for schedule(static)
        for (std::size_t p = 0; p < n; ++p) xda[p] = static_cast<double>((xa[p] - lo[a]) * scale);
      }
    }
  }
  // The prefilter's slack covers the rounding of (x - lo) to double (2^-53 of the box each).
  double box = 0, extent = 0;
  const auto r = static_cast<double>(radius_ * scale);
  for (int a = 0; a < Dim; ++a) {
    box = std::max(box, static_cast<double>((hi[a] - lo[a]) * scale));
    if constexpr (std::is_same_v<Scalar, double>)
      extent = std::max({extent, std::abs(static_cast<double>(hi[a])), std::abs(static_cast<double>(lo[a]))});
  }
  prefilter_radius_ = bypass ? 1.0 : r * (1 + 0x1p-40) + 0x1p-48 * (box + r);
  // The x window compares doubles: the shifted, scaled copy in long double, x itself in double
  // (whose comparison rounds on the scale of |x|).
  if constexpr (std::is_same_v<Scalar, double>)
    window_radius_ = r * (1 + 0x1p-40) + 0x1p-48 * (extent + r);
  else
    window_radius_ = prefilter_radius_;
  // The rows of cells that hold particles: consecutive in cell order. Dense grids: from the
  // grid's row ranges (one look-up per row); sparse ones: from the particles' cells.
  rows_.clear();
  if (grid_.dense()) {
    for (long long z = 0; z < grid_.extent(2); ++z)
      for (long long y = 0; y < grid_.extent(1); ++y) {
        const auto [b, e] = grid_.row(y, z);
        if (b < e) rows_.push_back(Row{b, e, y, z});
      }
  } else {
    for (std::size_t p = 0; p < n; ++p) {
      const auto c = grid_.cell(order[p]);
      if (rows_.empty() || rows_.back().y != c[1] || rows_.back().z != c[2]) {
        if (!rows_.empty()) rows_.back().end = p;
        rows_.push_back(Row{p, n, c[1], c[2]});
      }
    }
  }
}

template <int Dim, typename Scalar>
double BatchGrid<Dim, Scalar>::memory_bytes() const {
  double b = grid_.memory_bytes() +
             static_cast<double>(volume_.capacity() * sizeof(Scalar) + side_.capacity() * sizeof(int));
  for (const auto& xa : x_) b += static_cast<double>(xa.capacity() * sizeof(Scalar));
  for (const auto& xa : xd_) b += static_cast<double>(xa.capacity() * sizeof(double));
  return b;
}

template <int Dim, typename Scalar>
void evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid, std::span<const Scalar> field,
                    const Kernel& kernel, Scalar h, Scalar cond_max, Evaluation<Dim, Scalar>& ev, int threads) {
  if (!batch_supports(scheme))
    throw InputError("batch evaluation: scheme '" + std::string(scheme) + "' is not one of sph, shepard, cspm");
  if (!(h > Scalar(0)) || !std::isfinite(h)) throw InputError("h must be positive and finite");
  if (field.size() != grid.size()) throw InputError("batch evaluation: the field does not belong to this particle set");
  if (grid.radius() != Scalar(kernel.support()) * h)
    throw InputError("batch evaluation: the grid was built for another radius than support * h");
  const Kind kind = scheme == "sph" ? Kind::sph : scheme == "shepard" ? Kind::shepard : Kind::cspm;
  check_kernel_supports(kernel, kind == Kind::shepard ? 0 : 1, std::string(scheme));
  const std::size_t n = grid.size();
  ev.outputs = batch_outputs<Dim>(kind);
  ev.targets.resize(n);
  for (std::size_t i = 0; i < n; ++i) ev.targets[i] = static_cast<Index>(i);
  ev.values.resize(n * ev.outputs.size());  // every entry is written below
  ev.diagnostics.resize(n);
  thread_local std::vector<Scalar> scratch;  // the field in cell order, reused across calls
  std::vector<Scalar>& f_sorted = scratch;    // (a plain reference: shared by the threads below)
  f_sorted.resize(n + static_cast<std::size_t>(batch_lanes<Scalar>));
  const auto order = grid.order();
  Scalar* fs = f_sorted.data();
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (std::size_t p = 0; p < n; ++p) fs[p] = field[order[p]];
  std::fill(f_sorted.begin() + static_cast<std::ptrdiff_t>(n), f_sorted.end(), Scalar(0));
  const Scalar norm = kernel.normalisation<Dim, Scalar>();
  kernel.visit([&](auto k) {
    using R = Radial<decltype(k), Dim, Scalar>;
    switch (kind) {
      case Kind::sph: run<Kind::sph, R>(grid, f_sorted, norm, h, cond_max, threads, ev); break;
      case Kind::shepard: run<Kind::shepard, R>(grid, f_sorted, norm, h, cond_max, threads, ev); break;
      case Kind::cspm: run<Kind::cspm, R>(grid, f_sorted, norm, h, cond_max, threads, ev); break;
    }
  });
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid,
                                       std::span<const Scalar> field, const Kernel& kernel, Scalar h,
                                       Scalar cond_max, int threads) {
  Evaluation<Dim, Scalar> ev;
  evaluate_batch(scheme, grid, field, kernel, h, cond_max, ev, threads);
  return ev;
}

template <int Dim, typename Scalar>
PackedNeighbors<Dim, Scalar> pack_neighbors(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& lists,
                                            Scalar radius, std::span<const Index> targets,
                                            std::span<const Scalar> field) {
  const std::size_t n = particles.size();
  if (lists.size() != n) throw InputError("pack_neighbors: the neighbour lists do not belong to this particle set");
  if (field.size() != n) throw InputError("pack_neighbors: the field does not belong to this particle set");
  if (!(radius > Scalar(0)) || !std::isfinite(radius)) throw InputError("pack_neighbors: the radius must be positive and finite");
  constexpr std::size_t L = batch_lanes<Scalar>;
  PackedNeighbors<Dim, Scalar> pk;
  pk.radius = radius;
  pk.targets.assign(targets.begin(), targets.end());
  pk.offsets.reserve(targets.size() + 1);
  pk.offsets.push_back(0);
  for (const Index i : targets) {
    if (i >= n) throw InputError("pack_neighbors: target " + std::to_string(i) + " is not a particle (n = " + std::to_string(n) + ")");
    const auto nb = lists.of(i);
    const std::size_t padded = (nb.size() + L - 1) / L * L;
    int same = 0;
    for (std::size_t k = 0; k < padded; ++k) {
      const bool real = k < nb.size();
      const Index j = real ? nb[k] : i;
      for (int a = 0; a < Dim; ++a)
        pk.d[static_cast<std::size_t>(a)].push_back(real ? particles.positions[j][a] - particles.positions[i][a]
                                                          : a == 0 ? radius / 2 : Scalar(0));
      pk.volume.push_back(real ? particles.volumes[j] : Scalar(0));
      pk.f.push_back(field[j]);
      same += real && particles.sides[j] == particles.sides[i] ? 1 : 0;
    }
    pk.offsets.push_back(pk.volume.size());
    pk.n_neighbors.push_back(static_cast<int>(nb.size()));
    pk.n_same_side.push_back(same);
    pk.f_target.push_back(field[i]);
  }
  return pk;
}

template <int Dim, typename Scalar>
void evaluate_packed(const PackedNeighbors<Dim, Scalar>& packed, const Kernel& kernel, Scalar h, Scalar cond_max,
                     Evaluation<Dim, Scalar>& ev, int threads) {
  if (!(h > Scalar(0)) || !std::isfinite(h)) throw InputError("h must be positive and finite");
  if (packed.radius != Scalar(kernel.support()) * h)
    throw InputError("evaluate_packed: the neighbours were packed for another radius than support * h");
  check_kernel_supports(kernel, 1, "cspm");
  ev.outputs = batch_outputs<Dim>(Kind::cspm);
  ev.targets = packed.targets;
  ev.values.resize(packed.targets.size() * ev.outputs.size());  // every entry is written
  ev.diagnostics.resize(packed.targets.size());
  const Scalar norm = kernel.normalisation<Dim, Scalar>();
  kernel.visit([&](auto k) { run_packed<Radial<decltype(k), Dim, Scalar>>(packed, norm, h, cond_max, threads, ev); });
}

template class BatchGrid<1, double>;
template class BatchGrid<2, double>;
template class BatchGrid<3, double>;
template class BatchGrid<1, long double>;
template class BatchGrid<2, long double>;
template class BatchGrid<3, long double>;
template Evaluation<1, double> evaluate_batch<1, double>(std::string_view, const BatchGrid<1, double>&, std::span<const double>, const Kernel&, double, double, int);
template Evaluation<2, double> evaluate_batch<2, double>(std::string_view, const BatchGrid<2, double>&, std::span<const double>, const Kernel&, double, double, int);
template Evaluation<3, double> evaluate_batch<3, double>(std::string_view, const BatchGrid<3, double>&, std::span<const double>, const Kernel&, double, double, int);
template Evaluation<1, long double> evaluate_batch<1, long double>(std::string_view, const BatchGrid<1, long double>&, std::span<const long double>, const Kernel&, long double, long double, int);
template Evaluation<2, long double> evaluate_batch<2, long double>(std::string_view, const BatchGrid<2, long double>&, std::span<const long double>, const Kernel&, long double, long double, int);
template Evaluation<3, long double> evaluate_batch<3, long double>(std::string_view, const BatchGrid<3, long double>&, std::span<const long double>, const Kernel&, long double, long double, int);

template void evaluate_batch<1, double>(std::string_view, const BatchGrid<1, double>&, std::span<const double>, const Kernel&, double, double, Evaluation<1, double>&, int);
template void evaluate_batch<1, long double>(std::string_view, const BatchGrid<1, long double>&, std::span<const long double>, const Kernel&, long double, long double, Evaluation<1, long double>&, int);
template void evaluate_batch<2, double>(std::string_view, const BatchGrid<2, double>&, std::span<const double>, const Kernel&, double, double, Evaluation<2, double>&, int);
template void evaluate_batch<2, long double>(std::string_view, const BatchGrid<2, long double>&, std::span<const long double>, const Kernel&, long double, long double, Evaluation<2, long double>&, int);
template void evaluate_batch<3, double>(std::string_view, const BatchGrid<3, double>&, std::span<const double>, const Kernel&, double, double, Evaluation<3, double>&, int);
template void evaluate_batch<3, long double>(std::string_view, const BatchGrid<3, long double>&, std::span<const long double>, const Kernel&, long double, long double, Evaluation<3, long double>&, int);

template struct PackedNeighbors<1, double>;
template PackedNeighbors<1, double> pack_neighbors<1, double>(const ParticleSet<1, double>&, const NeighborLists&, double, std::span<const Index>, std::span<const double>);
template void evaluate_packed<1, double>(const PackedNeighbors<1, double>&, const Kernel&, double, double, Evaluation<1, double>&, int);
template struct PackedNeighbors<2, double>;
template PackedNeighbors<2, double> pack_neighbors<2, double>(const ParticleSet<2, double>&, const NeighborLists&, double, std::span<const Index>, std::span<const double>);
template void evaluate_packed<2, double>(const PackedNeighbors<2, double>&, const Kernel&, double, double, Evaluation<2, double>&, int);
template struct PackedNeighbors<3, double>;
template PackedNeighbors<3, double> pack_neighbors<3, double>(const ParticleSet<3, double>&, const NeighborLists&, double, std::span<const Index>, std::span<const double>);
template void evaluate_packed<3, double>(const PackedNeighbors<3, double>&, const Kernel&, double, double, Evaluation<3, double>&, int);
template struct PackedNeighbors<1, long double>;
template PackedNeighbors<1, long double> pack_neighbors<1, long double>(const ParticleSet<1, long double>&, const NeighborLists&, long double, std::span<const Index>, std::span<const long double>);
template void evaluate_packed<1, long double>(const PackedNeighbors<1, long double>&, const Kernel&, long double, long double, Evaluation<1, long double>&, int);
template struct PackedNeighbors<2, long double>;
template PackedNeighbors<2, long double> pack_neighbors<2, long double>(const ParticleSet<2, long double>&, const NeighborLists&, long double, std::span<const Index>, std::span<const long double>);
template void evaluate_packed<2, long double>(const PackedNeighbors<2, long double>&, const Kernel&, long double, long double, Evaluation<2, long double>&, int);
template struct PackedNeighbors<3, long double>;
template PackedNeighbors<3, long double> pack_neighbors<3, long double>(const ParticleSet<3, long double>&, const NeighborLists&, long double, std::span<const Index>, std::span<const long double>);
template void evaluate_packed<3, long double>(const PackedNeighbors<3, long double>&, const Kernel&, long double, long double, Evaluation<3, long double>&, int);

}  // namespace mfv
