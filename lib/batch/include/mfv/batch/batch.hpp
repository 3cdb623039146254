// Batch evaluation of the pairwise-sum schemes over a whole particle set (issue 8).
//
// sph, shepard and cspm need, per particle, only sums over its neighbours:
//   s0 = sum V w,  s1 = sum V w f,  g_b = sum V w'/q rho_b (f_j - f_i),
//   B_ab = sum V w'/q rho_a rho_b                       (rho = (x_j - x_i) / h, q = |rho|)
// so they are evaluated here without stencils, without virtual calls and without allocation
// per particle: the particles are put in cell order once (BatchGrid, the spatial sort and the
// neighbour structure in one), copied into structure-of-arrays form, and each particle's
// candidates are, in each of the 3^(Dim-1) adjacent rows of cells (sorted by x), the window
// |x_j - x_i| < radius + slack, filtered by the same strict
// test as find_neighbors (|x_j - x_i|^2 < radius^2). In double the candidate loop runs in
// explicit vectors of batch_lanes (4 or 8, see below) doubles (std::experimental::simd: the vectorisation does not
// depend on the compiler's heuristics); each lane keeps its own partial sums, added in a fixed
// order at the end, so a particle's result depends only on the input, never on the thread
// count or the schedule (OpenMP over rows of cells).
//
// The operators are the ones of mfv/schemes/scheme.hpp (same outputs, same diagnostics); only
// the order of the sums differs, so the values agree with evaluate() to round-off (tested in
// tests/batch/test_batch.cpp). Singular: fewer neighbours than unknowns, a zero Shepard sum,
// or a gradient system whose 1-norm condition number exceeds 1 / (eps Dim) (the rank test of a
// pivoted LU at working precision); statuses are then classified against cond_max as in
// evaluate(). Not for interfaces: every neighbour is used (the schemes' N(i)); n_same_side is
// still counted from the sides.
#pragma once

#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/cell_grid.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/schemes/scheme.hpp"

#include <array>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

namespace mfv {

/// The schemes evaluate_batch() computes: sph, shepard, cspm.
bool batch_supports(std::string_view scheme);

#ifndef MFV_BATCH_LANES
#error "MFV_BATCH_LANES (4 or 8) is a compile definition of the MFVerify::batch target (lib/batch/CMakeLists.txt): link it"
#endif

/// Lanes of the batch loops: MFV_BATCH_LANES doubles (explicit std::experimental::simd vectors),
/// one long double. The build chooses 8 where batch.cpp is compiled for AVX-512 (MFV_NATIVE on
/// such a machine), else 4. A particle's lane sums are added in a fixed order: with 4 lanes
/// (l0 + l1) + (l2 + l3); with 8, the halves first, h_q = l_q + l_(q+4), then (h0 + h1) + (h2 + h3).
/// So the double batch's bits depend on the build (the lanes, and FMA with MFV_NATIVE), never on
/// the thread count.
template <typename Scalar>
inline constexpr int batch_lanes = std::is_same_v<Scalar, double> ? MFV_BATCH_LANES : 1;
static_assert(MFV_BATCH_LANES == 4 || MFV_BATCH_LANES == 8, "MFV_BATCH_LANES must be 4 or 8");

/// The particles in cell order, as structure of arrays, with the cell grid of one radius.
template <int Dim, typename Scalar>
class BatchGrid {
 public:
  /// Bins and copies the particles (positions, volumes, sides). radius: the search radius,
  /// kernel.support() * h.
  BatchGrid(const ParticleSet<Dim, Scalar>& particles, Scalar radius);
  /// Bins and copies again (moved particles, another radius), reusing the storage.
  void rebuild(const ParticleSet<Dim, Scalar>& particles, Scalar radius);

  std::size_t size() const { return grid_.size(); }
  /// Heap memory held (grid and copies), in bytes.
  double memory_bytes() const;
  Scalar radius() const { return radius_; }
  const CellGrid<Dim, Scalar>& cells() const { return grid_; }
  /// order()[p]: the particle at sorted position p.
  std::span<const Index> order() const { return grid_.order(); }
  /// Coordinate a of the particle at sorted position p (arrays padded for the vector lanes).
  const std::vector<Scalar>& x(int a) const { return x_[static_cast<std::size_t>(a)]; }
  /// Long double only: coordinate a relative to the box corner, times 2^-k for the radius's
  /// binade 2^k, rounded to double (the prefilter of the candidate loop; all 0 for a box above
  /// 2^500 radii, where every candidate of a row is tested exactly); empty in double.
  const std::vector<double>& x_double(int a) const { return xd_[static_cast<std::size_t>(a)]; }
  /// Radius of the double prefilter, in the units of x_double: the search radius plus a slack
  /// covering its rounding.
  double prefilter_radius() const { return prefilter_radius_; }
  /// A row of cells holding particles: sorted positions [begin, end) at (y, z), sorted by x.
  struct Row {
    std::size_t begin, end;
    long long y, z;
  };
  const std::vector<Row>& rows() const { return rows_; }
  /// The x coordinates the candidate windows compare (double; shifted in long double) and the
  /// window's half width: the radius plus a slack covering the comparison's rounding.
  const double* x_window() const {
    if constexpr (std::is_same_v<Scalar, double>) return x_[0].data();
    else return xd_[0].data();
  }
  double window_radius() const { return window_radius_; }
  const std::vector<Scalar>& volume() const { return volume_; }
  const std::vector<int>& side() const { return side_; }

 private:
  void copy(const ParticleSet<Dim, Scalar>& particles);

  Scalar radius_;
  double prefilter_radius_ = 0, window_radius_ = 0;
  std::vector<Row> rows_;
  CellGrid<Dim, Scalar> grid_;
  std::array<std::vector<Scalar>, Dim> x_;
  std::array<std::vector<double>, Dim> xd_;
  std::vector<Scalar> volume_;
  std::vector<int> side_;
};

/// Evaluates sph, shepard or cspm at every particle (Evaluation::targets = 0..n-1, values in
/// particle order). The grid must have radius kernel.support() * h. threads <= 0: OpenMP's
/// default. Throws InputError for an unsupported scheme, a field of the wrong size, a
/// non-positive h or a grid of another radius.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid,
                                       std::span<const Scalar> field, const Kernel& kernel, Scalar h,
                                       Scalar cond_max, int threads = 0);

/// The same into `out`, reusing its storage (repeated evaluations allocate nothing).
template <int Dim, typename Scalar>
void evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid, std::span<const Scalar> field,
                    const Kernel& kernel, Scalar h, Scalar cond_max, Evaluation<Dim, Scalar>& out, int threads = 0);

/// A benchmark instrument (`mfverify bench --sections bound`, docs/performance.md): targets'
/// neighbours gathered once, contiguously, as the batch cspm reads them (offsets x_j - x_i,
/// volumes, field values), each target's run padded to the vector lanes with zero volumes.
/// evaluate_packed() runs the batch cspm's arithmetic on it (the same lane sums, kernel
/// profile, solve and diagnostics) with no candidate selection at all: no windows, no distance
/// test, no lane without a neighbour except the padding of each target's last chunk. Its rate
/// bounds what any candidate selection could give the batch loop. Not an evaluator: the packed
/// offsets are only valid for the positions they were packed from.
template <int Dim, typename Scalar>
struct PackedNeighbors {
  std::vector<Index> targets;                 ///< the particles packed, in packing order
  std::vector<std::size_t> offsets;           ///< targets[t]'s run: [offsets[t], offsets[t + 1])
  std::vector<int> n_neighbors, n_same_side;  ///< per target, as in Diagnostics
  std::vector<Scalar> f_target;               ///< f_i per target
  std::array<std::vector<Scalar>, Dim> d;     ///< x_j - x_i per entry (padding: radius / 2 in x)
  std::vector<Scalar> volume, f;              ///< V_j and f_j per entry (padding: 0 and f_i)
  Scalar radius = 0;
};

/// Packs the neighbours (the lists of find_neighbors at radius) of the targets. Throws
/// InputError for a field or lists that do not belong to the particles, or a target out of range.
template <int Dim, typename Scalar>
PackedNeighbors<Dim, Scalar> pack_neighbors(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& lists,
                                            Scalar radius, std::span<const Index> targets,
                                            std::span<const Scalar> field);

/// cspm at the packed targets (Evaluation::targets = packed.targets), the batch cspm's
/// arithmetic. The packing must be of radius kernel.support() * h. threads <= 0: OpenMP's default.
template <int Dim, typename Scalar>
void evaluate_packed(const PackedNeighbors<Dim, Scalar>& packed, const Kernel& kernel, Scalar h, Scalar cond_max,
                     Evaluation<Dim, Scalar>& out, int threads = 0);

}  // namespace mfv
