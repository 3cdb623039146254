// The vector width of the batch loops: MFV_BATCH_LANES, a PUBLIC compile definition of the
// MFVerify::batch target (chosen in lib/batch/CMakeLists.txt).
#pragma once

#include <type_traits>

namespace mfv {

#ifndef MFV_BATCH_LANES
#error "MFV_BATCH_LANES (4 or 8) is a compile definition of the MFVerify::batch target (lib/batch/CMakeLists.txt): link it"
#endif

/// Lanes of the batch loops: MFV_BATCH_LANES doubles (explicit std::experimental::simd vectors),
/// one long double. The build chooses 8 where the batch module is compiled for AVX-512 (MFV_NATIVE on
/// such a machine), else 4. A particle's lane sums are added in a fixed order: with 4 lanes
/// (l0 + l1) + (l2 + l3); with 8, the halves first, h_q = l_q + l_(q+4), then (h0 + h1) + (h2 + h3).
/// So the double batch's bits depend on the build (the lanes, and FMA with MFV_NATIVE), never on
/// the thread count.
template <typename Scalar>
inline constexpr int batch_lanes = std::is_same_v<Scalar, double> ? MFV_BATCH_LANES : 1;
static_assert(MFV_BATCH_LANES == 4 || MFV_BATCH_LANES == 8, "MFV_BATCH_LANES must be 4 or 8");

}  // namespace mfv
