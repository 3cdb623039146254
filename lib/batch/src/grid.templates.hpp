// BatchGrid's members (mfv/batch/grid.hpp): the particles binned by the cell grid, copied in
// cell order as structure of arrays, the double copies of long double coordinates, and the rows
// of cells.
// Definitions for the one translation unit of the batch loops, lib/batch/src/batch.cpp, which
// includes it and instantiates them (see there why the loops are one translation unit).
#pragma once

#include "mfv/batch/grid.hpp"
#include "mfv/batch/lanes.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

namespace mfv {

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
    // without it (the distance: docs/performance.md).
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

}  // namespace mfv
