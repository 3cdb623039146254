#include "mfv/neighbors/neighbor_lists.hpp"

#include "mfv/core/error.hpp"
#include "mfv/neighbors/cell_grid.hpp"

#include <omp.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <array>
#include <iterator>
#include <cmath>
#include <limits>
#include <numeric>
#include <type_traits>

namespace mfv {

namespace {

template <typename Scalar>
void check_radius(Scalar radius, std::size_t n) {
  if (!(radius > Scalar(0)) || !std::isfinite(radius))
    throw InputError("neighbour search: the support radius must be positive and finite");
  if (n >= std::numeric_limits<Index>::max())
    throw InputError("neighbour search: more than 2^32 - 2 particles");
}

/// Collects, for every particle, the candidates of its adjacent cells, filters by distance and
/// sorts. `for_each_candidate(i, emit)` calls emit(j) for every candidate j of particle i.
template <int Dim, typename Scalar, typename Candidates>
NeighborLists assemble(std::span<const Vec<Dim, Scalar>> points, Scalar radius,
                       Candidates&& for_each_candidate, const std::vector<char>* wanted = nullptr) {
  const Scalar r2 = radius * radius;
  NeighborLists out;
  out.offsets.assign(points.size() + 1, 0);
  std::vector<Index> mine;
  for (std::size_t i = 0; i < points.size(); ++i) {
    mine.clear();
    if (wanted && !(*wanted)[i]) {
      out.offsets[i + 1] = out.indices.size();
      continue;
    }
    for_each_candidate(i, [&](std::size_t j) {
      if (squared_distance(points[j], points[i]) < r2) mine.push_back(static_cast<Index>(j));
    });
    std::sort(mine.begin(), mine.end());
    out.indices.insert(out.indices.end(), mine.begin(), mine.end());
    out.offsets[i + 1] = out.indices.size();
  }
  return out;
}

}  // namespace

template <int Dim, typename Scalar>
NeighborLists find_neighbors_brute_force(std::span<const Vec<Dim, Scalar>> points, Scalar radius) {
  check_radius(radius, points.size());
  return assemble<Dim, Scalar>(points, radius, [&](std::size_t, auto&& emit) {
    for (std::size_t j = 0; j < points.size(); ++j) emit(j);
  });
}

/// Sorts a short, nearly sorted list (candidates arrive cell by cell): by insertion up to 128
/// entries (the 3D lists of h = 1.3 dx have about 75, where insertion beats std::sort),
/// std::sort above.
void sort_small(Index* first, Index* last) {
  if (last - first > 128) {
    std::sort(first, last);
    return;
  }
  for (Index* a = first + 1; a < last; ++a) {
    const Index x = *a;
    Index* b = a;
    for (; b > first && b[-1] > x; --b) *b = b[-1];
    *b = x;
  }
}

/// The double prefilter of a search in a wider scalar: near(si, k) is true for every pair whose
/// distance in the scalar type is below the radius (and for some a little farther). Inactive
/// for double; the copies and where it is bypassed: prefilter_scale() (neighbor_lists.hpp).
template <int Dim, typename Scalar>
struct Prefilter {
  bool active = false;
  std::vector<double> shifted;  ///< (x - lo) 2^-k in double, Dim per particle, in cell order
  double limit2 = 0;            ///< the squared double distance below which a pair is kept

  Prefilter(std::span<const Vec<Dim, Scalar>> points, std::span<const Index> order, Scalar radius,
            const Vec<Dim, Scalar>& lo, const Vec<Dim, Scalar>& hi)
      : lo_(lo) {
    if constexpr (!std::is_same_v<Scalar, double>) {
      scale_ = prefilter_scale<Dim, Scalar>(radius, lo, hi);
      if (scale_ == 0) return;
      Scalar box = 0;
      for (int a = 0; a < Dim; ++a) box = std::max(box, (hi[a] - lo[a]) * scale_);
      // Each shifted coordinate is (x - lo) 2^-k rounded to double: off by at most 2^-53 of the
      // scaled box (plus the scalar's own rounding of the difference, far smaller); a
      // difference of two such, rounded again, by at most 2^-51 of (box + radius) in all, and
      // the distance over Dim <= 3 axes by less than 2^-49 of (box + radius), all scaled. The
      // margin is 2^-40 of it, and the squared limit is rounded up by 2^-40 more: no pair below
      // the radius is dropped. The scaled radius is in [1, 2).
      box_ = static_cast<double>(box);
      limit2 = limit2_for(radius);
      const std::size_t n = points.size();
      shifted.resize(n * static_cast<std::size_t>(Dim));
#pragma omp parallel for schedule(static)
      for (std::size_t k = 0; k < n; ++k) shift(points[order[k]], shifted.data() + k * Dim);
      active = true;
    } else {
      (void)points, (void)order, (void)radius, (void)hi;
    }
  }

  /// The squared double distance below which a pair is kept for a radius at most the one the
  /// prefilter was built for (a per-pair radius of a variable-radius search).
  double limit2_for(Scalar radius) const {
    const double r = static_cast<double>(radius * scale_);
    const double margin = 0x1p-40 * (box_ + r);
    return (r + margin) * (r + margin) * (1 + 0x1p-40);
  }

  /// A particle's shifted coordinates, the same bits for a target as for a candidate.
  void shift(const Vec<Dim, Scalar>& x, double* out) const {
    for (int a = 0; a < Dim; ++a) out[a] = static_cast<double>((x[a] - lo_[a]) * scale_);
  }
  /// Whether candidate k (a position in cell order) may be within the radius of the target
  /// whose shifted coordinates are `si`.
  bool near(const double* si, std::size_t k) const { return near(si, k, limit2); }
  bool near(const double* si, std::size_t k, double limit) const {
    double d2 = 0;
    for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) {
      const double d = shifted[k * Dim + a] - si[a];
      d2 += d * d;
    }
    return d2 < limit;
  }

 private:
  Vec<Dim, Scalar> lo_;
  Scalar scale_ = 1;  ///< 2^-k, k the binade of the radius
  double box_ = 0;    ///< the largest scaled box edge
};

/// The lists of the targets (every particle, or those `wanted`), assembled in fixed blocks of
/// targets in cell order, each filled by one thread into its own buffer: the lists do not
/// depend on the thread count. (In cell order, not by number, for the same reason.)
/// fill(i, candidates) writes target i's neighbours, ascending, into candidates[0, count) (growing
/// it as needed) and returns count.
template <typename Fill>
NeighborLists assemble_blocks(std::span<const Index> order, const std::vector<char>* wanted, Fill&& fill) {
  const std::size_t n = order.size();
  constexpr std::size_t block = 2048;
  const std::size_t n_blocks = (n + block - 1) / block;
  std::vector<std::vector<Index>> lists(n_blocks);
  NeighborLists out;
  out.offsets.assign(n + 1, 0);
#pragma omp parallel
  {
    std::vector<Index> candidates;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t b = 0; b < n_blocks; ++b) {
      auto& buffer = lists[b];
      for (std::size_t p = b * block; p < std::min(n, (b + 1) * block); ++p) {
        const Index i = order[p];
        std::size_t count = 0;
        if (!wanted || (*wanted)[i]) {
          count = fill(i, candidates);
          buffer.insert(buffer.end(), candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(count));
        }
        out.offsets[i + 1] = count;
      }
      buffer.shrink_to_fit();  // the growth's slack is not held until the copy
    }
  }
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  // Each target's list to its place, block by block in parallel; the lists' pages become
  // resident as they are written (UninitializedAllocator), and the blocks are freed as they are
  // copied, in rounds whose freed memory goes back to the system before the next: the memory of
  // the lists is held about once, not twice (docs/mpi.md, "Memory").
  out.indices.resize(out.offsets[n]);
  constexpr std::size_t rounds = 16;
  for (std::size_t round = 0; round < rounds; ++round) {
    const auto lo = static_cast<long>(n_blocks * round / rounds), hi = static_cast<long>(n_blocks * (round + 1) / rounds);
#pragma omp parallel for schedule(static)
    for (long bb = lo; bb < hi; ++bb) {
      const auto b = static_cast<std::size_t>(bb);
      if (lists[b].empty()) continue;  // (a subset of targets: most blocks have none)
      const Index* from = lists[b].data();
      for (std::size_t p = b * block; p < std::min(n, (b + 1) * block); ++p) {
        const Index i = order[p];
        const std::size_t count = out.offsets[i + 1] - out.offsets[i];
        std::copy_n(from, count, out.indices.begin() + static_cast<std::ptrdiff_t>(out.offsets[i]));
        from += count;
      }
      std::vector<Index>().swap(lists[b]);
    }
#if defined(__GLIBC__)
    if (hi > lo && out.indices.size() > (std::size_t{1} << 24)) malloc_trim(0);  // glibc keeps freed arena pages otherwise
#endif
  }
  return out;
}

template <int Dim, typename Scalar>
NeighborLists cell_search(std::span<const Vec<Dim, Scalar>> points, Scalar radius, const std::vector<char>* wanted) {
  const CellGrid<Dim, Scalar> grid(points, radius);
  const std::size_t n = points.size();
  const Scalar r2 = radius * radius;
  const auto order = grid.order();
  // Wider scalars (long double): a prefilter in double on coordinates shifted by the box's lower
  // corner, with a margin that no rounding reaches, then the exact test in the scalar type on
  // the candidates it keeps (in 3D about a fifth). The lists are those of the exact test alone.
  const Prefilter<Dim, Scalar> pre(points, order, radius, grid.lower(), grid.upper());
  // The exact test in double reads the candidates' positions in cell order, from a copy: read
  // at the particles' own numbers they are scattered wherever the numbering is unlike the cell
  // order (docs/performance.md has the figures). The same values, so the same lists. Not for a
  // subset of targets (find_neighbors_of): there the copy of every position costs more than the
  // scattered reads it saves.
  std::vector<Vec<Dim, Scalar>> sorted;
  if (!pre.active && !wanted) {
    sorted.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < n; ++k) sorted[k] = points[order[k]];
  }
  return assemble_blocks(order, wanted, [&](Index i, std::vector<Index>& candidates) {
    std::size_t count = 0;
    const auto& xi = points[i];
    // Every candidate k (position in cell order) for which keep(k, j) holds, without a branch on
    // the test (about a third of the candidates pass, which a branch predicts badly): each is
    // written, the count advances only for those kept.
    const auto collect = [&](auto keep) {
      grid.for_each_adjacent_row(grid.cell(i), [&](std::size_t begin, std::size_t end) {
        if (candidates.size() < count + (end - begin)) candidates.resize(2 * (count + (end - begin)));
        for (std::size_t k = begin; k < end; ++k) {
          const Index j = order[k];
          candidates[count] = j;
          count += static_cast<std::size_t>(keep(k, j));
        }
      });
    };
    if (pre.active) {
      double si[Dim];
      pre.shift(xi, si);
      collect([&](std::size_t k, Index) { return pre.near(si, k); });
      // Then the exact test on those the double filter kept, compacted the same way.
      std::size_t kept = 0;
      for (std::size_t c = 0; c < count; ++c) {
        const Index j = candidates[c];
        candidates[kept] = j;
        kept += static_cast<std::size_t>(squared_distance(points[j], xi) < r2);
      }
      count = kept;
    } else if (!sorted.empty()) {
      collect([&](std::size_t k, Index) { return squared_distance(sorted[k], xi) < r2; });
    } else {
      collect([&](std::size_t, Index j) { return squared_distance(points[j], xi) < r2; });
    }
    sort_small(candidates.data(), candidates.data() + count);
    return count;
  });
}

template <int Dim, typename Scalar>
NeighborLists find_neighbors(std::span<const Vec<Dim, Scalar>> points, Scalar radius) {
  return cell_search<Dim, Scalar>(points, radius, nullptr);
}

template <int Dim, typename Scalar>
NeighborLists find_neighbors_of(std::span<const Vec<Dim, Scalar>> points, Scalar radius, std::span<const Index> targets) {
  std::vector<char> wanted(points.size(), 0);
  for (const Index t : targets) {
    if (t >= points.size()) throw InputError("neighbour search: target " + std::to_string(t) + " does not exist");
    wanted[t] = 1;
  }
  return cell_search<Dim, Scalar>(points, radius, &wanted);
}

namespace {

/// The smallest and largest radius; InputError naming the first particle whose radius is not
/// positive and finite, or a count that differs from the points'.
template <typename Scalar>
std::pair<Scalar, Scalar> radius_range(std::span<const Scalar> radii, std::size_t n) {
  if (radii.size() != n)
    throw InputError("neighbour search: " + std::to_string(radii.size()) + " radii for " + std::to_string(n) + " particles");
  check_radius(Scalar(1), n);
  Scalar lo = std::numeric_limits<Scalar>::infinity(), hi = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (!(radii[j] > Scalar(0)) || !std::isfinite(radii[j]))
      throw InputError("neighbour search: the support radius of particle " + std::to_string(j) + " is not positive and finite");
    lo = std::min(lo, radii[j]);
    hi = std::max(hi, radii[j]);
  }
  return {lo, hi};
}

/// The variable-radius cell search: target i looks at the cells within bound(i) >= every pair
/// radius it can have and keeps j where |x_ij| < pair_radius(mode, r_i, r_j). Cells have an edge
/// of max(r_min, r_max / 8): a particle with a larger radius reaches ceil(r_i / edge) cells, so
/// the fine end of a graded set is not searched with the coarse end's cells.
template <int Dim, typename Scalar, typename Bound>
NeighborLists variable_cell_search(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode,
                                   Bound&& bound, const std::vector<char>* wanted) {
  const auto [r_min, r_max] = radius_range(radii, points.size());
  if (points.empty()) return NeighborLists{{0}, {}};  // (no radius to size cells with)
  const Scalar edge = std::max(r_min, r_max / 8);
  const CellGrid<Dim, Scalar> grid(points, edge);
  const auto order = grid.order();
  const Prefilter<Dim, Scalar> pre(points, order, r_max, grid.lower(), grid.upper());
  return assemble_blocks(order, wanted, [&](Index i, std::vector<Index>& candidates) {
    const Scalar b = bound(i);
    long long reach = 1;
    while (Scalar(reach) * edge < b) ++reach;
    std::size_t count = 0;
    double si[Dim] = {};
    double limit = 0;
    if (pre.active) {
      pre.shift(points[i], si);
      limit = pre.limit2_for(b);
    }
    grid.for_each_row_within(grid.cell(i), reach, [&](std::size_t begin, std::size_t end) {
      if (candidates.size() < count + (end - begin)) candidates.resize(2 * (count + (end - begin)));
      for (std::size_t k = begin; k < end; ++k) {
        const Index j = order[k];
        if (pre.active && !pre.near(si, k, limit)) continue;
        const Scalar r = pair_radius(mode, radii[i], radii[j]);
        candidates[count] = j;
        count += static_cast<std::size_t>(squared_distance(points[j], points[i]) < r * r);
      }
    });
    sort_small(candidates.data(), candidates.data() + count);
    return count;
  });
}

/// The lists with i in out(j) for every j in in(i): ascending, as i is visited in order. In
/// parallel by ranges of j, each range's thread reading every list and writing only its own
/// columns: the same lists at any thread count.
NeighborLists transpose(const NeighborLists& in) {
  const std::size_t n = in.size();
  NeighborLists out;
  out.offsets.assign(n + 1, 0);
  for (const Index j : in.indices) ++out.offsets[j + 1];
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  out.indices.resize(in.indices.size());
  std::vector<std::size_t> next(out.offsets.begin(), out.offsets.end() - 1);
  const long n_ranges = std::max(1, omp_get_max_threads());
#pragma omp parallel for schedule(static, 1)
  for (long r = 0; r < n_ranges; ++r) {
    const auto lo = static_cast<Index>(n * static_cast<std::size_t>(r) / static_cast<std::size_t>(n_ranges));
    const auto hi = static_cast<Index>(n * static_cast<std::size_t>(r + 1) / static_cast<std::size_t>(n_ranges));
    for (std::size_t i = 0; i < n; ++i)
      for (const Index j : in.of(i))
        if (j >= lo && j < hi) out.indices[next[j]++] = static_cast<Index>(i);
  }
  return out;
}

/// Per particle i the sorted union of a(i) and b(i), keeping j where keep(i, j); in parallel
/// (a count pass, then each list written at its offset).
template <typename Keep>
NeighborLists merge_lists(const NeighborLists& a, const NeighborLists& b, Keep&& keep) {
  const std::size_t n = a.size();
  NeighborLists out;
  out.offsets.assign(n + 1, 0);
  const auto each = [&](std::size_t i, auto&& emit) {
    const auto x = a.of(i), y = b.of(i);
    std::size_t p = 0, q = 0;
    while (p < x.size() || q < y.size()) {
      Index j;
      if (q == y.size() || (p < x.size() && x[p] < y[q])) j = x[p++];
      else if (p == x.size() || y[q] < x[p]) j = y[q++];
      else j = x[p++], ++q;
      if (keep(i, j)) emit(j);
    }
  };
  const auto n_long = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 1024)
  for (long ii = 0; ii < n_long; ++ii) {
    std::size_t c = 0;
    each(static_cast<std::size_t>(ii), [&](Index) { ++c; });
    out.offsets[static_cast<std::size_t>(ii) + 1] = c;
  }
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  out.indices.resize(out.offsets[n]);
#pragma omp parallel for schedule(dynamic, 1024)
  for (long ii = 0; ii < n_long; ++ii) {
    Index* to = out.indices.data() + out.offsets[static_cast<std::size_t>(ii)];
    each(static_cast<std::size_t>(ii), [&](Index j) { *to++ = j; });
  }
  return out;
}

}  // namespace

template <int Dim, typename Scalar>
NeighborLists find_neighbors(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode) {
  // gather by cells; scatter its transpose (j in S(i) iff i in G(j): the same test); average the
  // union (|x_ij| < max(r_i, r_j)); mean the union filtered by (r_i + r_j) / 2 <= max(r_i, r_j).
  NeighborLists gather = variable_cell_search<Dim, Scalar>(points, radii, HMode::gather, [&](Index i) { return radii[i]; }, nullptr);
  if (mode == HMode::gather) return gather;
  NeighborLists scatter = transpose(gather);
  if (mode == HMode::scatter) return scatter;
  if (mode == HMode::average) return merge_lists(gather, scatter, [](std::size_t, Index) { return true; });
  return merge_lists(gather, scatter, [&](std::size_t i, Index j) {
    const Scalar r = pair_radius(mode, radii[i], radii[j]);
    return squared_distance(points[j], points[i]) < r * r;
  });
}

template <int Dim, typename Scalar>
NeighborLists find_neighbors_of(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode,
                                std::span<const Index> targets) {
  const auto range = radius_range(radii, points.size());
  std::vector<char> wanted(points.size(), 0);
  for (const Index t : targets) {
    if (t >= points.size()) throw InputError("neighbour search: target " + std::to_string(t) + " does not exist");
    wanted[t] = 1;
  }
  const Scalar r_max = range.second;
  return variable_cell_search<Dim, Scalar>(
      points, radii, mode, [&](Index i) { return mode == HMode::gather ? radii[i] : std::max(radii[i], r_max); }, &wanted);
}

template <int Dim, typename Scalar>
NeighborLists find_neighbors_brute_force(std::span<const Vec<Dim, Scalar>> points, std::span<const Scalar> radii, HMode mode) {
  (void)radius_range(radii, points.size());
  NeighborLists out;
  out.offsets.assign(points.size() + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < points.size(); ++j) {
      const Scalar r = pair_radius(mode, radii[i], radii[j]);
      if (squared_distance(points[j], points[i]) < r * r) out.indices.push_back(static_cast<Index>(j));
    }
    out.offsets[i + 1] = out.indices.size();
  }
  return out;
}

#define MFV_VARIABLE_SEARCH(D, S)                                                                                     \
  template NeighborLists find_neighbors<D, S>(std::span<const Vec<D, S>>, std::span<const S>, HMode);                 \
  template NeighborLists find_neighbors_of<D, S>(std::span<const Vec<D, S>>, std::span<const S>, HMode,               \
                                                 std::span<const Index>);                                            \
  template NeighborLists find_neighbors_brute_force<D, S>(std::span<const Vec<D, S>>, std::span<const S>, HMode);
MFV_VARIABLE_SEARCH(1, double)
MFV_VARIABLE_SEARCH(2, double)
MFV_VARIABLE_SEARCH(3, double)
MFV_VARIABLE_SEARCH(1, long double)
MFV_VARIABLE_SEARCH(2, long double)
MFV_VARIABLE_SEARCH(3, long double)
#undef MFV_VARIABLE_SEARCH

template NeighborLists find_neighbors<1, double>(std::span<const Vec<1, double>>, double);
template NeighborLists find_neighbors<2, double>(std::span<const Vec<2, double>>, double);
template NeighborLists find_neighbors<3, double>(std::span<const Vec<3, double>>, double);
template NeighborLists find_neighbors<1, long double>(std::span<const Vec<1, long double>>, long double);
template NeighborLists find_neighbors<2, long double>(std::span<const Vec<2, long double>>, long double);
template NeighborLists find_neighbors<3, long double>(std::span<const Vec<3, long double>>, long double);
template NeighborLists find_neighbors_of<1, double>(std::span<const Vec<1, double>>, double, std::span<const Index>);
template NeighborLists find_neighbors_of<2, double>(std::span<const Vec<2, double>>, double, std::span<const Index>);
template NeighborLists find_neighbors_of<3, double>(std::span<const Vec<3, double>>, double, std::span<const Index>);
template NeighborLists find_neighbors_of<1, long double>(std::span<const Vec<1, long double>>, long double, std::span<const Index>);
template NeighborLists find_neighbors_of<2, long double>(std::span<const Vec<2, long double>>, long double, std::span<const Index>);
template NeighborLists find_neighbors_of<3, long double>(std::span<const Vec<3, long double>>, long double, std::span<const Index>);
template NeighborLists find_neighbors_brute_force<1, double>(std::span<const Vec<1, double>>, double);
template NeighborLists find_neighbors_brute_force<2, double>(std::span<const Vec<2, double>>, double);
template NeighborLists find_neighbors_brute_force<3, double>(std::span<const Vec<3, double>>, double);
template NeighborLists find_neighbors_brute_force<1, long double>(std::span<const Vec<1, long double>>, long double);
template NeighborLists find_neighbors_brute_force<2, long double>(std::span<const Vec<2, long double>>, long double);
template NeighborLists find_neighbors_brute_force<3, long double>(std::span<const Vec<3, long double>>, long double);

}  // namespace mfv
