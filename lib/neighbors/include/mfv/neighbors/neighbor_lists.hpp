// Fixed-radius neighbour search.
//
// Policy at the support radius: j is a neighbour of i when |x_j - x_i| < radius (strict), the
// squared distance (squared_distance() below, summed axis by axis) compared with radius^2 in
// the scalar type. A particle at exactly the support
// radius has W = 0 and, for every kernel and derivative order the library allows, zero kernel
// derivatives there as well (cubic and Wendland C2: C2, used up to second derivatives; quintic
// and Wendland C4: C4, up to third), so leaving it out changes no value; it only keeps it out
// of the neighbour counts. Every particle is its own neighbour.
//
// Order: each list is sorted by ascending particle index, so the order (and with it every sum)
// does not depend on the cell layout, the search algorithm or the thread count.
#pragma once

#include "mfv/core/smoothing.hpp"
#include "mfv/core/types.hpp"

#include <algorithm>
#include <cmath>

#include <memory>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace mfv {

/// The squared distance of the neighbour test: the squares of x_j - x_i rounded one by one and
/// summed over the axes in order, (d_0^2 + d_1^2) + d_2^2. Every search compares this with
/// radius^2 (find_neighbors, find_neighbors_of, the brute-force twin, and the batch loops of
/// mfv/batch/batch.hpp, which sum the same way), so they agree at the radius to the last bit.
/// (Eigen's squaredNorm adds d_0^2 + (d_1^2 + d_2^2) in 3D, which can differ by an ulp: the
/// batch, summing in axis order, lost pairs at the radius that the lists had; found by
/// tests/fuzz/fuzz_neighbors.cpp.) Compiled without FMA contraction: lib/neighbors with
/// -ffp-contract=off (its CMakeLists.txt), and the batch rounds its squares explicitly.
template <int Dim, typename Scalar>
inline Scalar squared_distance(const Vec<Dim, Scalar>& xj, const Vec<Dim, Scalar>& xi) {
  Scalar r2 = 0;
  for (int a = 0; a < Dim; ++a) {
    const Scalar d = xj[a] - xi[a];
    r2 += d * d;
  }
  return r2;
}

/// The scale of a wider scalar's double prefilter (the generic search's, neighbor_lists.cpp, and
/// the batch loops', mfv/batch/batch.hpp): the copies are (x - lo) 2^-k in double, 2^k the
/// radius's binade. The power of two is exact, so a copy's rounding is that of (x - lo) alone,
/// and any radius of the scalar's range fits double's (at 1e-3000 unscaled copies were 0, at
/// 1e3000 inf: tests/fuzz/fuzz_neighbors.cpp). Returns 0 where the prefilter must be bypassed
/// (every candidate to the exact test): a subnormal radius (2^-k overflows), or a box above 2^500
/// radii, where a squared difference of two copies or the squared prefilter radius could
/// overflow (below, d^2 <= 3 box^2 < 2^1002). (The batch's bound was 2^900: between 2^560 and
/// 2^900 radii its squared prefilter radius was inf, and a pair whose copies rounded to adjacent
/// doubles, 2^-52 box apart, would have had d^2 = inf and been dropped. No set reaches that: two
/// distinct long doubles within a radius of each other lie within about 2^64 radii of 0, and
/// (x - lo) at more than 2^128 radii rounds both to one value; the bound should not rest on it.)
template <int Dim, typename Scalar>
Scalar prefilter_scale(Scalar radius, const Vec<Dim, Scalar>& lo, const Vec<Dim, Scalar>& hi) {
  const Scalar scale = std::ldexp(Scalar(1), -std::ilogb(radius));
  if (!std::isfinite(scale)) return 0;
  for (int a = 0; a < Dim; ++a)
    if (!((hi[a] - lo[a]) * scale <= Scalar(0x1p500L))) return 0;
  return scale;
}

/// std::allocator, but resize() leaves new elements of a trivial type uninitialised: the lists
/// of a large set are written once, and a page of them is only resident once its lists are
/// copied into it (so a search does not hold its per-block buffers and the whole lists at once).
template <typename T>
struct UninitializedAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// Neighbour lists in compressed-row form: the neighbours of i are
/// indices[offsets[i] .. offsets[i+1]), ascending.
struct NeighborLists {
  std::vector<std::size_t> offsets;  ///< size n + 1
  std::vector<Index, UninitializedAllocator<Index>> indices;

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::span<const Index> of(std::size_t i) const {
    return {indices.data() + offsets[i], offsets[i + 1] - offsets[i]};
  }
};

/// Cell-list search: cells of edge `radius`, each particle looks in its 3^Dim adjacent cells.
/// O(N) in time and memory for particle sets whose bounding box holds at most a few cells per
/// particle; sparser sets fall back to a sorted cell index (O(N log N)). Throws InputError for
/// a non-positive or non-finite radius and for more than 2^32 - 1 particles.
template <int Dim, typename Scalar>
NeighborLists find_neighbors(std::span<const Vec<Dim, Scalar>> points, Scalar radius);

/// The same lists, but only for the target particles (the others get empty lists): a few
/// evaluation points in a large set cost O(N) instead of O(N k).
template <int Dim, typename Scalar>
NeighborLists find_neighbors_of(std::span<const Vec<Dim, Scalar>> points, Scalar radius, std::span<const Index> targets);

/// Variable radii (per-particle smoothing lengths, mfv/core/smoothing.hpp): radii[j] = kappa h_j
/// > 0, and j is a neighbour of i where squared_distance(x_j, x_i) < R * R, R =
/// pair_radius(mode, radii[i], radii[j]) (every search compares exactly this). gather and
/// scatter lists are not symmetric. Cells of max(r_min, r_max / 8), each particle reaching as far
/// as its radius needs. InputError for a radius that is not positive and finite (naming the
/// particle) or a count unlike the points'.
template <int Dim, typename Scalar>
NeighborLists find_neighbors(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode);

/// The same lists for the targets only (every target searched to the largest radius but in gather mode).
template <int Dim, typename Scalar>
NeighborLists find_neighbors_of(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode,
                                std::span<const Index> targets);

/// The O(N^2) twin of the variable-radius search.
template <int Dim, typename Scalar>
NeighborLists find_neighbors_brute_force(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode);

/// The O(N^2) twin: every pair tested. For tests and tiny sets.
template <int Dim, typename Scalar>
NeighborLists find_neighbors_brute_force(std::span<const Vec<Dim, Scalar>> points, Scalar radius);

}  // namespace mfv
