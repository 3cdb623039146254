#include "mfv/neighbors/cell_grid.hpp"

#include "mfv/core/error.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>
#include <string>
#include <tuple>
#include <utility>

#include <omp.h>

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
  order_.resize(n);
  if (n == 0) {
    cells_.clear();
    linear_.clear();
    start_.assign(2, 0);
    return;
  }
  find_bounding_box(points);
  const Binning binning = choose_cells(radius, n);
  bin(points, binning);
  if (dense_)
    sort_dense(points, static_cast<std::size_t>(binning.n_cells));
  else
    sort_sparse(points);
}

template <int Dim, typename Scalar>
void CellGrid<Dim, Scalar>::find_bounding_box(std::span<const Vec<Dim, Scalar>> points) {
  // The bounding box in parallel (min and max do not depend on the order); the first
  // non-finite particle, if any, is then found in order for the message.
  const std::size_t n = points.size();
  Vec<Dim, Scalar> lo = points[0], hi = points[0];
  bool finite = true;
#pragma omp parallel
  {
    // Finiteness without a branch per coordinate: p * 0 is a zero for a finite p and NaN for
    // an infinite or NaN one, and a NaN stays in the sum.
    Vec<Dim, Scalar> tlo = points[0], thi = points[0], zeros = Vec<Dim, Scalar>::Zero();
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = points[i];
      zeros += p * Scalar(0);
      tlo = tlo.cwiseMin(p);
      thi = thi.cwiseMax(p);
    }
    const bool tfinite = (zeros.array() == Scalar(0)).all();
#pragma omp critical(mfv_cell_grid_box)
    {
      finite = finite && tfinite;
      lo = lo.cwiseMin(tlo);
      hi = hi.cwiseMax(thi);
    }
  }
  if (!finite)
    for (std::size_t i = 0; i < n; ++i)
      if (!points[i].allFinite())
        throw InputError("neighbour search: particle " + std::to_string(i) + " has a non-finite coordinate");
  lo_ = lo;
  hi_ = hi;
}

template <int Dim, typename Scalar>
std::pair<long double, long double> CellGrid<Dim, Scalar>::cells_on_axes(Scalar edge) {
  long double total = 1, widest = 0;
  for (int a = 0; a < Dim; ++a) {
    const long double e = std::floor(static_cast<long double>(hi_[a] - lo_[a]) / static_cast<long double>(edge)) + 1;
    total *= e;
    widest = std::max(widest, e);
    extent_[static_cast<std::size_t>(a)] = e < 4e18L ? static_cast<long long>(e) : (1LL << 62);
  }
  return std::pair{total, widest};
}

template <int Dim, typename Scalar>
typename CellGrid<Dim, Scalar>::Binning CellGrid<Dim, Scalar>::choose_cells(Scalar radius, std::size_t n) {
  // With a cell edge of at least `radius`, every neighbour lies in one of the 3^Dim adjacent
  // cells, provided the binning's rounding cannot push a pair at a distance just below the
  // radius two cells apart. The binning computes q = (p - lo) / edge, at most e (the cells on
  // the axis), with a relative error of at most 3 u (u the unit roundoff of its arithmetic; in
  // double the quotient is a product by the rounded 1 / edge: the difference, the reciprocal and
  // the product round once each): two particles' q differ from the exact ones by at most 6 u e
  // together, while the edge's margin over the radius leaves 1 - 1 / (1 + delta), about delta.
  // So: double arithmetic (u = 2^-53) with delta = 2^-20 while e <= 2^28 (6 u e <= 2^-22.4);
  // beyond that, long double (u = 2^-64; a division, 2 u) with delta = max(2^-20, 2^-58 e)
  // (4 u e <= delta / 16), the difference p - lo taken in long double too. A wider edge only
  // adds candidates: no list changes, the distance test decides.
  Binning b;
  b.edge = radius * (Scalar(1) + std::ldexp(Scalar(1), -20));
  long double widest;
  std::tie(b.n_cells, widest) = cells_on_axes(b.edge);
  // Double binning also needs double to hold the scales: a long double edge below 2^-450 or a
  // box above 2^450 (a wider scalar's range) would round to 0 or overflow to inf in double, and
  // 0 / 0 or inf / inf would then convert to an integer (undefined behaviour).
  bool double_holds = true;
  if constexpr (!std::is_same_v<Scalar, double>) {
    double_holds = b.edge >= Scalar(0x1p-450L) && b.edge <= Scalar(0x1p450L);
    for (int a = 0; a < Dim; ++a) double_holds = double_holds && hi_[a] - lo_[a] <= Scalar(0x1p450L);
  }
  b.wide = widest > 0x1p28L || !double_holds;  // the binning in long double
  if (b.wide && 0x1p-58L * widest > 0x1p-20L) {
    // e only shrinks as the edge grows, so the margin chosen from the first count still holds.
    b.edge = static_cast<Scalar>(static_cast<long double>(radius) * (1 + 0x1p-58L * widest));
    b.n_cells = cells_on_axes(b.edge).first;
  }
  dense_ = b.n_cells <= 4.0L * static_cast<long double>(n) + 64;
  return b;
}

template <int Dim, typename Scalar>
void CellGrid<Dim, Scalar>::bin(std::span<const Vec<Dim, Scalar>> points, const Binning& binning) {
  const std::size_t n = points.size();
  const Vec<Dim, Scalar>& lo = lo_;
  // Dense grids keep each particle's linear cell index (the counting sort's key; cell() decodes
  // it), sparse ones its cell.
  if (dense_) {
    linear_.resize(n);
    cells_.clear();
  } else {
    cells_.resize(n);
    linear_.clear();
  }
  // q = (p - lo) / edge >= 0 (lo is the minimum, and the subtraction's rounding is monotone), so
  // truncation is the floor; the clamp takes q = e (the upper corner) into the last cell.
  if (binning.wide) {
    const auto edge_l = static_cast<long double>(binning.edge);
    bin_by(n, [&](std::size_t i, long long* c) {
      for (int a = 0; a < Dim; ++a) {
        const long double q = (static_cast<long double>(points[i][a]) - static_cast<long double>(lo[a])) / edge_l;
        c[a] = std::min(static_cast<long long>(std::min(q, 0x1p62L)), extent_[static_cast<std::size_t>(a)] - 1);
      }
    });
  } else {
    // In double whatever the scalar: monotone in the coordinate (so a consistent binning), its
    // rounding inside the margin (choose_cells()), and no x87 control-word switches. The axes
    // scaled as one vector, by the reciprocal of the edge: a multiply instead of a division
    // (divpd, the binning's bottleneck).
    const Vec<Dim, double> inv_edges = Vec<Dim, double>::Constant(1.0 / static_cast<double>(binning.edge));
    bin_by(n, [&](std::size_t i, long long* c) {
      const Vec<Dim, double> q = (points[i] - lo).template cast<double>().cwiseProduct(inv_edges);
      for (int a = 0; a < Dim; ++a) c[a] = std::min(static_cast<long long>(q[a]), extent_[static_cast<std::size_t>(a)] - 1);
    });
  }
}

template <int Dim, typename Scalar>
template <typename Quotients>
void CellGrid<Dim, Scalar>::bin_by(std::size_t n, Quotients quotients) {
  if (dense_) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      long long c[Dim];
      quotients(i, c);
      long long l = 0;
      for (int a = Dim - 1; a >= 0; --a) l = l * extent_[static_cast<std::size_t>(a)] + c[a];
      linear_[i] = static_cast<std::size_t>(l);
    }
  } else {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      Cell& c = cells_[i];  // in place: a local copy made GCC store it twice
      c = Cell{0, 0, 0};
      quotients(i, c.data());
    }
  }
}

template <int Dim, typename Scalar>
void CellGrid<Dim, Scalar>::sort_dense(std::span<const Vec<Dim, Scalar>> points, std::size_t total) {
  // Counting sort by linear cell index, in parallel: each thread counts a contiguous part of
  // the particles into its own histogram, the offsets are laid out cell by cell (thread parts
  // in thread order), and each thread places its part, so every cell is in index order
  // whatever the thread count; the insertion sort below then puts it in the total order
  // (x, y, z, index).
  const std::size_t n = points.size();
  start_.assign(total + 1, 0);
  const int max_threads = static_cast<int>(std::clamp<std::size_t>(n / 4096, 1, static_cast<std::size_t>(omp_get_max_threads())));
  fill_.assign(static_cast<std::size_t>(max_threads) * total, 0);
#pragma omp parallel num_threads(max_threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()), nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
    std::size_t* const count = fill_.data() + t * total;
    for (std::size_t i = begin; i < end; ++i) ++count[linear_[i]];
#pragma omp barrier
#pragma omp single
    {
      std::size_t running = 0;
      for (std::size_t c = 0; c < total; ++c) {
        start_[c] = running;
        for (std::size_t u = 0; u < nt; ++u) {
          const std::size_t k = fill_[u * total + c];
          fill_[u * total + c] = running;
          running += k;
        }
      }
      start_[total] = running;
    }
    for (std::size_t i = begin; i < end; ++i) order_[count[linear_[i]]++] = static_cast<Index>(i);
#pragma omp barrier
    // Inside each cell by x, then y, z and index: every row of cells is then sorted by x.
#pragma omp for schedule(static)
    for (std::size_t c = 0; c < total; ++c) {
      Index* first = order_.data() + start_[c];
      const std::size_t m = start_[c + 1] - start_[c];
      // The points of the cell 8 ahead prefetched: the sort's loads are a gather in the
      // caller's numbering (y fastest: every cell's columns 8 KB apart), and the tie-break's
      // comparisons of y (equal x: every cell of an exact lattice) make its misses cost more
      // (the distance and the figures: docs/performance.md).
      if (c + 8 < total)
        for (std::size_t k = start_[c + 8]; k < start_[c + 9]; ++k) __builtin_prefetch(&points[order_[k]]);
      for (std::size_t a2 = 1; a2 < m; ++a2) {
        const Index v = first[a2];
        const Scalar xv = points[v][0];
        std::size_t b2 = a2;
        // x_less(points, v, u) spelled out in two tests, x first with v's x in a register (a
        // little faster than the plain call `b2 > 0 && x_less(points, v, first[b2 - 1])`); both
        // end in tie_less, so the orders cannot differ.
        for (; b2 > 0; --b2) {
          const Index u = first[b2 - 1];
          const Scalar xu = points[u][0];
          if (!(xv <= xu)) break;
          if (!(xv < xu) && !tie_less(points, v, u)) break;
          first[b2] = u;
        }
        first[b2] = v;
      }
    }
  }
}

template <int Dim, typename Scalar>
void CellGrid<Dim, Scalar>::sort_sparse(std::span<const Vec<Dim, Scalar>> points) {
  const std::size_t n = points.size();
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
