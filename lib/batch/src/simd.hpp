// The vector helpers of the batch loops: the simd type of the double lanes (VD), selects,
// maxima, loads, the rounded square of the distance test, the fixed-order reduction of lane sums,
// and their scalar twins for the one-lane long double loops.
// An internal header of the batch module (lib/batch/src): its definitions have internal linkage
// (an unnamed namespace), as when the module was one translation unit, so that each translation
// unit that includes it compiles and inlines its own copy.
//
// Included first by every translation unit that holds the batch loops (see below).
#pragma once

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
#include "mfv/batch/lanes.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <experimental/simd>
#include <type_traits>

namespace mfv {

namespace {

namespace stdx = std::experimental;

/// Lanes of the double loops: batch_lanes<double> doubles in explicit vectors
/// (std::experimental::simd with vector masks): 8 (one AVX-512 register) where the batch module is
/// compiled for AVX-512, else 4 (one AVX register; the faster width on AVX2). Long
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
// definition a > b ? a : b (so NaNs and signed zeros go the same way). GCC 12 at -O3 miscompiles
// stdx::max there (ipa-modref summarises libstdc++'s per-chunk lambda as never reading its first
// operand, and the callers' stores of it are deleted): guarded by tests/batch/test_batch.cpp at
// 8 lanes in scripts/generic-x86-64.sh and scripts/cross-aarch64.sh; docs/robustness.md, "Other
// architectures". Native ABIs (x86-64 with AVX or AVX-512) keep stdx::max. (GCC moves this code's
// 64-bit halves through MMX registers on generic x86-64, without emms: hence -mno-mmx,
// lib/batch/CMakeLists.txt.)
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
// not blend (its _S_blend_avx512, bits/simd_x86.h: "#ifdef __clang__ // FIXME: this does a
// boolean choice, not a blend"), so every where() assignment leaves its target unchanged:
// guarded by tests/batch/test_batch.cpp and tests/fuzz/fuzz_neighbors.cpp in the clang builds of
// CI (scripts/sanitize.sh) and scripts/fuzz.sh. Here the blend is the intrinsic, on the mask's
// bits (a one-byte bitmask in this ABI); where the types do not fit that, lane by lane (slower).
// GCC keeps libstdc++'s where().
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
  // Joined in registers: storing the two halves and loading them as one 64-byte vector is
  // slower (presumably a failed store forwarding).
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

/// The truth values of S: bool for a scalar, a vector mask for VD.
template <typename S>
using Mask = decltype(S() < S());

/// The lanes of v stored at dst (L values; aligned for a vector), or the scalar itself.
template <typename S, typename E>
void store_lanes(const S& v, E* dst) {
  if constexpr (std::is_same_v<S, E>) *dst = v;
  else v.copy_to(dst, stdx::vector_aligned);
}

}  // namespace

}  // namespace mfv
