// The batch loops' particle layout: the particles in cell order as structure of arrays, with
// the cell grid they were binned with (the spatial sort and the neighbour structure in one).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/neighbors/cell_grid.hpp"
#include "mfv/particles/particle_set.hpp"

#include <array>
#include <span>
#include <type_traits>
#include <vector>

namespace mfv {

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

}  // namespace mfv
