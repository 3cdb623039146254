#include "mfv/neighbors/cell_grid.hpp"

#include "mfv/core/error.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace mfv {

template <int Dim, typename Scalar>
CellGrid<Dim, Scalar>::CellGrid(std::span<const Vec<Dim, Scalar>> points, Scalar radius) {
  rebuild(points, radius);
}

template <int Dim, typename Scalar>
void CellGrid<Dim, Scalar>::rebuild(std::span<const Vec<Dim, Scalar>> points, Scalar radius) {
  extent_ = {1, 1, 1};
  lo_ = hi_ = Vec<Dim, Scalar>::Zero();
  dense_ = true;
  keys_.clear();
  start_.clear();
  if (!(radius > Scalar(0)) || !std::isfinite(radius))
    throw InputError("neighbour search: the support radius must be positive and finite");
  const std::size_t n = points.size();
  if (n >= std::numeric_limits<Index>::max()) throw InputError("neighbour search: more than 2^32 - 2 particles");
  cells_.resize(n);
  order_.resize(n);
  if (n == 0) {
    start_.assign(2, 0);
    return;
  }
  Vec<Dim, Scalar> lo = points[0], hi = points[0];
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = points[i];
    if (!p.allFinite())
      throw InputError("neighbour search: particle " + std::to_string(i) + " has a non-finite coordinate");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo_ = lo;
  hi_ = hi;
  // With a cell edge of at least `radius`, every neighbour lies in one of the 3^Dim adjacent
  // cells; the edge is made larger by 2^-20 so that rounding in (p - lo) / edge cannot push a
  // pair at a distance just below the radius two cells apart (that would need a relative
  // rounding error of 2^-20 over the whole box).
  const Scalar edge = radius * (Scalar(1) + std::ldexp(Scalar(1), -20));
  long double n_cells = 1;
  bool wide = false;  // some axis has more cells than the scalar's cell arithmetic resolves
  for (int a = 0; a < Dim; ++a) {
    const long double e = std::floor(static_cast<long double>(hi[a] - lo[a]) / static_cast<long double>(edge)) + 1;
    n_cells *= e;
    extent_[static_cast<std::size_t>(a)] = e < 4e18L ? static_cast<long long>(e) : (1LL << 62);
    wide = wide || e > 1e12L;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    Cell c{0, 0, 0};
    for (int a = 0; a < Dim; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      if (wide) {
        const long double v = std::floor(static_cast<long double>(points[i][a] - lo[a]) / static_cast<long double>(edge));
        c[ua] = static_cast<long long>(std::clamp(v, 0.0L, static_cast<long double>(extent_[ua] - 1)));
      } else {
        // In double whatever the scalar: monotone in the coordinate (so a consistent binning),
        // its rounding (2^-53) far inside the 2^-20 margin, and no x87 control-word switches.
        const double v = std::floor(static_cast<double>(points[i][a] - lo[a]) / static_cast<double>(edge));
        c[ua] = std::clamp(static_cast<long long>(v), 0LL, extent_[ua] - 1);
      }
    }
    cells_[i] = c;
  }
  dense_ = n_cells <= 4.0L * static_cast<long double>(n) + 64;
  if (dense_) {
    // Counting sort by linear cell index.
    const auto total = static_cast<std::size_t>(n_cells);
    start_.assign(total + 1, 0);
    fill_.resize(total);
    const auto linear = [&](const Cell& c) {
      return static_cast<std::size_t>((c[2] * extent_[1] + c[1]) * extent_[0] + c[0]);
    };
    for (const auto& c : cells_) ++start_[linear(c) + 1];
    std::partial_sum(start_.begin(), start_.end(), start_.begin());
    std::copy(start_.begin(), start_.end() - 1, fill_.begin());
    for (std::size_t i = 0; i < n; ++i) order_[fill_[linear(cells_[i])]++] = static_cast<Index>(i);
    // Inside each cell by x, then index: every row of cells is then sorted by x.
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < total; ++c) {
      Index* first = order_.data() + start_[c];
      const std::size_t m = start_[c + 1] - start_[c];
      for (std::size_t a = 1; a < m; ++a) {
        const Index v = first[a];
        std::size_t b = a;
        for (; b > 0 && x_less(points, v, first[b - 1]); --b) first[b] = first[b - 1];
        first[b] = v;
      }
    }
    return;
  }
  std::iota(order_.begin(), order_.end(), Index{0});
  std::sort(order_.begin(), order_.end(), [&](Index a, Index b) {
    return cells_[a] != cells_[b] ? key_less(cells_[a], cells_[b]) : x_less(points, a, b);
  });
  for (std::size_t k = 0; k < n; ++k) {
    const Cell& c = cells_[order_[k]];
    if (keys_.empty() || keys_.back() != c) {
      keys_.push_back(c);
      start_.push_back(k);
    }
  }
  start_.push_back(n);
}

template class CellGrid<1, double>;
template class CellGrid<2, double>;
template class CellGrid<3, double>;
template class CellGrid<1, long double>;
template class CellGrid<2, long double>;
template class CellGrid<3, long double>;

}  // namespace mfv
