// A cell grid over a particle set: the spatial sort behind the neighbour search and the batch
// evaluators.
//
// Cells have an edge of at least the search radius, so every neighbour of a particle lies in
// the 3^Dim cells around its own. Particles are put in cell order (x fastest, then y, then z; by
// x, then y, z and index, inside a cell), which is a spatial sort: the cells c + (-1..1, dy, dz) of one
// row are consecutive in that order, so the candidates of a particle are 3^(Dim-1) contiguous
// ranges, and every whole row of cells (all x at one y, z) is one range sorted by x. Dense sets
// index the cells directly; sparse sets (more than a few cells per particle in the bounding box)
// keep the occupied cells sorted and find a row by binary search. Everything is deterministic:
// no hashing, no thread dependence.
#pragma once

#include "mfv/core/types.hpp"

#include <algorithm>
#include <array>
#include <span>
#include <utility>
#include <vector>

namespace mfv {

template <int Dim, typename Scalar>
class CellGrid {
 public:
  using Cell = std::array<long long, 3>;

  /// Bins the points; throws InputError for a non-positive or non-finite radius, non-finite
  /// coordinates and more than 2^32 - 2 particles.
  CellGrid(std::span<const Vec<Dim, Scalar>> points, Scalar radius);
  /// Bins again (new positions or radius), reusing the storage.
  void rebuild(std::span<const Vec<Dim, Scalar>> points, Scalar radius);

  std::size_t size() const { return order_.size(); }
  /// Particle indices in cell order.
  std::span<const Index> order() const { return order_; }
  /// The cell of particle i (dense grids decode it from the particle's linear cell index).
  Cell cell(std::size_t i) const {
    if (!dense_) return cells_[i];
    const auto l = static_cast<long long>(linear_[i]), row = l / extent_[0];
    return Cell{l - row * extent_[0], row % extent_[1], row / extent_[1]};
  }
  bool dense() const { return dense_; }
  /// Corners of the particles' bounding box (zero for an empty set).
  const Vec<Dim, Scalar>& lower() const { return lo_; }
  const Vec<Dim, Scalar>& upper() const { return hi_; }
  /// Heap memory held, in bytes.
  double memory_bytes() const {
    return static_cast<double>(cells_.capacity() * sizeof(Cell) + order_.capacity() * sizeof(Index) +
                               (start_.capacity() + fill_.capacity() + linear_.capacity()) * sizeof(std::size_t) +
                               keys_.capacity() * sizeof(Cell));
  }

  /// Number of cells along axis a (1 beyond Dim).
  long long extent(int a) const { return extent_[static_cast<std::size_t>(a)]; }

  /// Positions [begin, end) into order() of the whole row of cells at (y, z), sorted by x
  /// (empty when out of range or unoccupied).
  std::pair<std::size_t, std::size_t> row(long long y, long long z) const {
    if (y < 0 || y >= extent_[1] || z < 0 || z >= extent_[2]) return {0, 0};
    if (dense_) {
      const auto first = static_cast<std::size_t>((z * extent_[1] + y) * extent_[0]);
      return {start_[first], start_[first + static_cast<std::size_t>(extent_[0])]};
    }
    const Cell lo_key{0, y, z}, hi_key{extent_[0], y, z};
    const auto first = std::lower_bound(keys_.begin(), keys_.end(), lo_key, key_less);
    const auto last = std::lower_bound(first, keys_.end(), hi_key, key_less);
    return {start_[static_cast<std::size_t>(first - keys_.begin())], start_[static_cast<std::size_t>(last - keys_.begin())]};
  }

  /// for_each_adjacent_row() with a reach of `reach` >= 1 cells: the rows of cells c + (-reach..reach,
  /// dy, dz), |dy|, |dz| <= reach. A particle within reach * radius of one in c lies in them (the
  /// edge's margin over the radius is relative, so it covers every multiple of it).
  template <typename F>
  void for_each_row_within(const Cell& c, long long reach, F&& f) const {
    const long long rz = Dim > 2 ? reach : 0, ry = Dim > 1 ? reach : 0;
    for (long long dz = -rz; dz <= rz; ++dz)
      for (long long dy = -ry; dy <= ry; ++dy) {
        const long long y = c[1] + dy, z = c[2] + dz;
        if (y < 0 || y >= extent_[1] || z < 0 || z >= extent_[2]) continue;
        const long long x0 = std::max(c[0] - reach, 0LL), x1 = std::min(c[0] + reach, extent_[0] - 1);
        std::size_t b, e;
        if (dense_) {
          const long long row = (z * extent_[1] + y) * extent_[0];
          b = start_[static_cast<std::size_t>(row + x0)];
          e = start_[static_cast<std::size_t>(row + x1 + 1)];
        } else {
          const Cell lo_key{x0, y, z}, hi_key{x1, y, z};
          const auto first = std::lower_bound(keys_.begin(), keys_.end(), lo_key, key_less);
          const auto last = std::upper_bound(first, keys_.end(), hi_key, key_less);
          b = start_[static_cast<std::size_t>(first - keys_.begin())];
          e = start_[static_cast<std::size_t>(last - keys_.begin())];
        }
        if (b < e) f(b, e);
      }
  }

  /// Calls f(begin, end) for the rows of cells adjacent to c (c's own row included): positions
  /// [begin, end) into order() of the particles in cells c + (-1..1, dy, dz), rows in ascending
  /// (dz, dy). Empty rows are skipped.
  template <typename F>
  void for_each_adjacent_row(const Cell& c, F&& f) const {
    for_each_row_within(c, 1, std::forward<F>(f));
  }

 private:
  /// The steps of rebuild(), in order, for a non-empty set and a valid radius.
  /// The binning's arithmetic: the cell edge (at least the radius, with the margin that keeps
  /// every neighbour in an adjacent cell despite the binning's rounding), the number of cells of
  /// the box at that edge, and whether the quotients are taken in long double (wide) or double.
  struct Binning {
    Scalar edge;
    long double n_cells;
    bool wide;
  };
  /// 1. lo_, hi_: the bounding box. Throws InputError naming the first particle with a
  ///    non-finite coordinate.
  void find_bounding_box(std::span<const Vec<Dim, Scalar>> points);
  /// 2. The edge and the arithmetic of the binning, extent_ and dense_ (at most about 4 cells
  ///    per particle: dense). Needs the box.
  Binning choose_cells(Scalar radius, std::size_t n);
  /// extent_ for a cell edge; returns the number of cells and the most on one axis.
  std::pair<long double, long double> cells_on_axes(Scalar edge);
  /// 3. Every particle's cell: linear_ (dense) or cells_ (sparse), by the binning.
  void bin(std::span<const Vec<Dim, Scalar>> points, const Binning& binning);
  /// bin()'s loop over the particles, with quotients(i, c) writing particle i's cell along
  /// every axis into c.
  template <typename Quotients>
  void bin_by(std::size_t n, Quotients quotients);
  /// 4. Dense: order_ and start_ by a counting sort on linear_ (total cells), then each cell by
  ///    x_less(); the same order at any thread count.
  void sort_dense(std::span<const Vec<Dim, Scalar>> points, std::size_t total);
  /// 4. Sparse: order_ by cell, then x_less(); keys_ and start_ for the occupied cells.
  void sort_sparse(std::span<const Vec<Dim, Scalar>> points);

  /// The order inside a cell: by x, ties by y, then z, then index. Ties in x are the rule on a
  /// lattice; broken by index, they made the batch's sums (and bits) depend on the numbering
  /// there. Only coincident particles (equal in every coordinate) are left to the index.
  static bool x_less(std::span<const Vec<Dim, Scalar>> points, Index a, Index b) {
    const Scalar xa = points[a][0], xb = points[b][0];
    return xa != xb ? xa < xb : tie_less(points, a, b);
  }
  /// x_less() for equal x.
  static bool tie_less(std::span<const Vec<Dim, Scalar>> points, Index a, Index b) {
    for (int d = 1; d < Dim; ++d)
      if (points[a][d] != points[b][d]) return points[a][d] < points[b][d];
    return a < b;
  }
  /// (z, y, x) lexicographic: the cell order.
  static bool key_less(const Cell& a, const Cell& b) {
    if (a[2] != b[2]) return a[2] < b[2];
    if (a[1] != b[1]) return a[1] < b[1];
    return a[0] < b[0];
  }

  std::array<long long, 3> extent_{1, 1, 1};
  Vec<Dim, Scalar> lo_ = Vec<Dim, Scalar>::Zero(), hi_ = Vec<Dim, Scalar>::Zero();
  bool dense_ = true;
  std::vector<Cell> cells_;        ///< sparse only: per particle, its cell
  std::vector<Index> order_;       ///< particles in cell order
  std::vector<std::size_t> start_; ///< dense: per linear cell (+1); sparse: per occupied cell (+1)
  std::vector<Cell> keys_;         ///< sparse only: the occupied cells, sorted
  std::vector<std::size_t> fill_;  ///< dense only: scratch of the counting sort
  std::vector<std::size_t> linear_; ///< dense only: per particle, its cell's linear index
};

}  // namespace mfv
