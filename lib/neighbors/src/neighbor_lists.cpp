#include "mfv/neighbors/neighbor_lists.hpp"

#include "mfv/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace mfv {

namespace {

template <typename Scalar>
void check_radius(Scalar radius, std::size_t n) {
  if (!(radius > Scalar(0)) || !std::isfinite(radius))
    throw InputError("neighbour search: the support radius must be positive and finite");
  if (n >= std::numeric_limits<Index>::max())
    throw InputError("neighbour search: more than 2^32 - 2 particles");
}

using Cell = std::array<long long, 3>;

/// Calls f(d) for the 3^Dim cells d adjacent to c (c included), in a fixed order.
template <int Dim, typename F>
void for_each_adjacent_cell(const Cell& c, F&& f) {
  const long long z0 = Dim > 2 ? -1 : 0, y0 = Dim > 1 ? -1 : 0;
  for (long long dz = z0; dz <= -z0; ++dz)
    for (long long dy = y0; dy <= -y0; ++dy)
      for (long long dx = -1; dx <= 1; ++dx) f(Cell{c[0] + dx, c[1] + dy, c[2] + dz});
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
      if ((points[j] - points[i]).squaredNorm() < r2) mine.push_back(static_cast<Index>(j));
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

template <int Dim, typename Scalar>
NeighborLists cell_search(std::span<const Vec<Dim, Scalar>> points, Scalar radius, const std::vector<char>* wanted) {
  check_radius(radius, points.size());
  const std::size_t n = points.size();
  if (n == 0) return NeighborLists{{0}, {}};
  Vec<Dim, Scalar> lo = points[0], hi = points[0];
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Cell coordinates relative to the lower corner. With a cell edge of at least `radius`, every
  // neighbour lies in one of the 3^Dim adjacent cells; the edge is made larger by 2^-20 so that
  // rounding in (p - lo) / edge cannot push a pair at a distance just below the radius two cells
  // apart (that would need a relative rounding error of 2^-20 over the whole box).
  const Scalar edge = radius * (Scalar(1) + std::ldexp(Scalar(1), -20));
  std::array<long long, 3> extent{1, 1, 1};
  long double n_cells = 1;
  for (int a = 0; a < Dim; ++a) {
    const long double e = std::floor(static_cast<long double>((hi[a] - lo[a]) / edge)) + 1;
    n_cells *= e;
    extent[static_cast<std::size_t>(a)] = e < 4e18L ? static_cast<long long>(e) : (1LL << 62);
  }
  const auto cell_of = [&](const Vec<Dim, Scalar>& p) {
    Cell c{0, 0, 0};
    for (int a = 0; a < Dim; ++a) {
      auto& ca = c[static_cast<std::size_t>(a)];
      const long double v = std::floor(static_cast<long double>((p[a] - lo[a]) / edge));
      const long double top = static_cast<long double>(extent[static_cast<std::size_t>(a)] - 1);
      ca = static_cast<long long>(std::clamp(v, 0.0L, top));
    }
    return c;
  };
  std::vector<Cell> cells(n);
  for (std::size_t i = 0; i < n; ++i) cells[i] = cell_of(points[i]);

  if (n_cells <= 4.0L * static_cast<long double>(n) + 64) {
    // Dense grid: counting sort of the particles by linear cell index.
    const auto linear = [&](const Cell& c) {
      return static_cast<std::size_t>((c[2] * extent[1] + c[1]) * extent[0] + c[0]);
    };
    const auto total = static_cast<std::size_t>(n_cells);
    std::vector<std::size_t> start(total + 1, 0);
    for (const auto& c : cells) ++start[linear(c) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    std::vector<Index> members(n);
    for (std::size_t i = 0; i < n; ++i) members[fill[linear(cells[i])]++] = static_cast<Index>(i);
    return assemble<Dim, Scalar>(points, radius, [&](std::size_t i, auto&& emit) {
      for_each_adjacent_cell<Dim>(cells[i], [&](const Cell& d) {
        for (std::size_t a = 0; a < 3; ++a)
          if (d[a] < 0 || d[a] >= extent[a]) return;
        const std::size_t l = linear(d);
        for (std::size_t k = start[l]; k < start[l + 1]; ++k) emit(members[k]);
      });
    }, wanted);
  }

  // Sparse sets: particles sorted by cell, adjacent cells found by binary search.
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), Index{0});
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return cells[a] != cells[b] ? cells[a] < cells[b] : a < b;
  });
  return assemble<Dim, Scalar>(points, radius, [&](std::size_t i, auto&& emit) {
    for_each_adjacent_cell<Dim>(cells[i], [&](const Cell& d) {
      auto it = std::lower_bound(order.begin(), order.end(), d,
                                 [&](Index a, const Cell& key) { return cells[a] < key; });
      for (; it != order.end() && cells[*it] == d; ++it) emit(*it);
    });
  }, wanted);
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
