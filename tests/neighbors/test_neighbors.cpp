// The cell-list search against its O(N^2) twin: identical lists (same indices, same order) on
// lattices, perturbed, clustered and sparse sets in 1, 2, 3 D; the support-radius policy.
#define BOOST_TEST_MODULE neighbors
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/neighbors/cell_grid.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/particles/periodic.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>
#include <string>
#include <type_traits>

namespace {
using mfv::Real;

template <int Dim, typename S>
void expect_same_as_brute_force(const std::vector<mfv::Vec<Dim, S>>& pts, S radius, const std::string& what) {
  const auto fast = mfv::find_neighbors<Dim, S>(pts, radius);
  const auto slow = mfv::find_neighbors_brute_force<Dim, S>(pts, radius);
  BOOST_TEST_CONTEXT(what << " (" << Dim << "D, " << pts.size() << " points)") {
    BOOST_TEST(fast.offsets == slow.offsets, boost::test_tools::per_element());
    BOOST_TEST(fast.indices == slow.indices, boost::test_tools::per_element());
  }
}

template <int Dim, typename S>
void run_all() {
  std::array<int, Dim> counts;
  counts.fill(Dim == 1 ? 200 : Dim == 2 ? 30 : 10);
  auto set = mfv::lattice<Dim, S>(counts, S(0.1), mfv::Vec<Dim, S>::Zero());
  // Radius an exact multiple of the spacing: many pairs at exactly the radius.
  expect_same_as_brute_force<Dim, S>(set.positions, S(0.2), "lattice, radius = 2 dx");
  expect_same_as_brute_force<Dim, S>(set.positions, S(0.13), "lattice, radius = 1.3 dx");
  mfv::perturb(set, S(0.04), 3);
  expect_same_as_brute_force<Dim, S>(set.positions, S(0.26), "perturbed lattice");
  // Lists longer than the insertion sort's limit (128): about 180 neighbours in 3D.
  if constexpr (Dim == 3) expect_same_as_brute_force<Dim, S>(set.positions, S(0.35), "perturbed lattice, long lists");
  // Clustered plus far outliers: the sparse (sorted-cell) path.
  std::vector<mfv::Vec<Dim, S>> sparse(set.positions.begin(), set.positions.begin() + 50);
  mfv::Vec<Dim, S> far = mfv::Vec<Dim, S>::Constant(S(1e6));
  sparse.push_back(far);
  far[0] += S(0.1);
  sparse.push_back(far);
  expect_same_as_brute_force<Dim, S>(sparse, S(0.25), "clustered with far outliers");
  expect_same_as_brute_force<Dim, S>({mfv::Vec<Dim, S>::Zero()}, S(1), "single particle");
}
}  // namespace

BOOST_AUTO_TEST_CASE(cell_list_equals_brute_force) {
  run_all<1, Real>();
  run_all<2, Real>();
  run_all<3, Real>();
  run_all<2, double>();
  run_all<3, double>();
}

// The long double search filters candidates in double first (with a margin) and decides in
// long double: pairs within a few long double ulps of the radius, which double cannot tell
// apart, must come out as the exact test alone says; and scales double cannot hold (beyond
// 2^450 or below 2^-450) must bypass the double filter.
BOOST_AUTO_TEST_CASE(long_double_filter_at_the_radius_and_at_extreme_scales) {
  const auto near_radius = [](Real scale, Real radius) {
    std::vector<mfv::Vec<3, Real>> pts;
    const mfv::Vec<3, Real> dir(1.0L / 3, 2.0L / 3, 2.0L / 3);
    for (int c = 0; c < 6; ++c) {
      const mfv::Vec<3, Real> origin = mfv::Vec<3, Real>::Constant(scale * Real(c) * 4 * radius);
      pts.push_back(origin);
      for (int k = -6; k <= 6; ++k) {
        const Real t = radius * (1 + Real(k) * std::numeric_limits<Real>::epsilon());
        pts.push_back(origin + t * dir);
        pts.push_back(origin - t * dir);
      }
    }
    return pts;
  };
  // A box much larger than the radius: the double margin (2^-40 of it) covers every case here.
  expect_same_as_brute_force<3, Real>(near_radius(1, 0.3L), 0.3L, "pairs within ulps of the radius");
  expect_same_as_brute_force<3, Real>(near_radius(1e3L, 0.3L), 0.3L, "pairs within ulps of the radius, wide box");
  const auto nb = mfv::find_neighbors<3, Real>(near_radius(1, 0.3L), 0.3L);
  std::size_t inside = 0;
  for (const auto j : nb.of(0)) inside += j != 0;
  BOOST_TEST(inside > 0u);  // some of the near pairs are in, so the case tests the boundary
  BOOST_TEST(inside < 26u);  // and some are out
  // Beyond double's range, and below it: only the exact test can decide.
  for (const Real scale : {1e2000L, 1e-2000L}) {  // squares still within long double
    const auto pts = near_radius(1, 0.3L * scale);
    expect_same_as_brute_force<3, Real>(pts, 0.3L * scale, "scale beyond double");
    const auto lists = mfv::find_neighbors<3, Real>(pts, 0.3L * scale);
    BOOST_TEST(lists.of(0).size() > 1u);
  }
}

// Boxes of very many cells: the binning's rounding grows with the cell count and must never put
// a pair just inside the radius two cells apart. The fuzzing case (a 9.5e11 box, r = 1.3: the
// double binning of the time lost the pair) and pairs placed across cell boundaries fail on that
// grid; the pairs spread at random over boxes of 1e10 (binning in long double), 1e15 and 1e17
// radii (a wider cell margin) cover the paths of today's grid.
BOOST_AUTO_TEST_CASE(pairs_near_the_radius_in_boxes_of_many_cells) {
  // Equal to the brute force, and every particle after the first two with its partner.
  const auto check = [](const auto& pts, auto radius, const std::string& what) {
    using S = decltype(radius);
    expect_same_as_brute_force<1, S>(pts, radius, what);
    const auto nb = mfv::find_neighbors<1, S>(pts, radius);
    std::size_t paired = 0;
    for (std::size_t i = 2; i < nb.size(); ++i) paired += nb.of(i).size() >= 2u;
    BOOST_TEST(paired == pts.size() - 2, what << ": " << paired << " of " << pts.size() - 2 << " particles paired");
  };
  // Pairs x, x + radius (1 - gap) after the box's two ends 0 and box; gap well above the
  // coordinates' rounding at the box's scale, so each pair is within the radius in the scalar.
  const auto pairs = [](auto box, auto radius, auto gap, auto place) {
    using S = decltype(box);
    std::vector<mfv::Vec<1, S>> pts{mfv::Vec<1, S>(S(0)), mfv::Vec<1, S>(box)};
    mfv::SplitMix64 rng(11);
    for (int k = 0; k < 200; ++k) {
      const S x = place(rng.uniform<S>());
      pts.emplace_back(x);
      pts.emplace_back(x + radius * (1 - gap));
    }
    return pts;
  };
  check(std::vector<mfv::Vec<1, Real>>{mfv::Vec<1, Real>(0.0L), mfv::Vec<1, Real>(9.5e11L),
                                     mfv::Vec<1, Real>(554856658434.039814174L), mfv::Vec<1, Real>(554856658435.339813888L)},
        1.3L, "the fuzzing case");
  {
    // Each first particle just below a cell boundary of the plain layout (edge r (1 + 2^-20)),
    // its partner 2^-20 r inside the radius: the old double binning rounded about a fifth of the
    // partners into the next cell but one.
    const Real r = 1.3L, edge = r * (1 + 0x1p-20L), box = 9e11L;
    check(pairs(box, r, 0x1p-20L, [&](Real v) { return (std::floor(v * (box / edge - 4)) + 2) * edge - r * 0x1p-30L; }), r,
          "pairs across cell boundaries, 9e11 box");
  }
  const auto spread = [&](auto box, auto radius, auto gap) {
    return pairs(box, radius, gap, [=](auto v) { return v * (box - 2 * radius) + radius; });
  };
  check(spread(1e10, 1.3, 0x1p-16), 1.3, "1e10 box (binning in long double)");
  check(spread(1e15L, 1.3L, 0x1p-12L), 1.3L, "1e15 box, long double");
  check(spread(1e17L, 1.3L, 0x1p-7L), 1.3L, "1e17 box, long double (a wider cell margin)");
}

// A property test: random sets at random scales (radii from 2^-450 to 2^450 and 1e-100 to 1e100,
// boxes from 1e-3 to 1e15 radii, offset far from the origin or not, some pairs placed within a
// few ulps of the radius), in long double and double, 1-3 D: the cell search equals the
// brute-force twin on every one. A fuzzer of this kind found the many-cells bug above, in 5 of
// 45,000 sets; these 1800 do not catch that bug (it needs pairs at cell boundaries, as placed in
// the test above), they guard the scales, the prefilter and its bypass in general.
template <int Dim, typename S>
void random_scales(std::uint64_t seed, int trials) {
  mfv::SplitMix64 rng(seed);
  const auto u = [&] { return rng.uniform<S>(); };
  for (int t = 0; t < trials; ++t) {
    const int mode = static_cast<int>(rng.next() % 4);
    const S limit = std::is_same_v<S, double> ? S(100) : S(450);  // double: 2^+-450 would square out of range
    const S radius = mode == 0   ? std::ldexp(S(1), static_cast<int>(limit)) * (1 - u() * S(1e-3))
                     : mode == 1 ? std::ldexp(S(1), -static_cast<int>(limit)) * (1 + u() * S(1e-3))
                                 : std::pow(S(10), (2 * u() - 1) * 100);
    const S box = radius * std::pow(S(10), u() * 18 - 3);
    const S offset = rng.next() % 2 ? S(0) : (rng.next() % 2 ? 1 : -1) * box * u() * 1000;
    std::vector<mfv::Vec<Dim, S>> pts;
    const int n = 2 + static_cast<int>(rng.next() % 60);
    for (int i = 0; i < n; ++i) {
      mfv::Vec<Dim, S> p;
      for (int a = 0; a < Dim; ++a) p[a] = offset + (2 * u() - 1) * box;
      pts.push_back(p);
    }
    for (int k = 0; k < 10; ++k) {  // pairs at the radius, give or take a few ulps
      mfv::Vec<Dim, S> dir;
      for (int a = 0; a < Dim; ++a) dir[a] = 2 * u() - 1;
      if (dir.norm() == 0) continue;
      dir /= dir.norm();
      const S d = radius * (1 + S(static_cast<int>(rng.next() % 7) - 3) * std::numeric_limits<S>::epsilon());
      const auto& base = pts[static_cast<std::size_t>(rng.next() % pts.size())];
      pts.push_back(base + d * dir);
    }
    bool finite = true;
    for (const auto& p : pts) finite = finite && p.allFinite();
    if (!finite) continue;
    expect_same_as_brute_force<Dim, S>(pts, radius, "random scales, trial " + std::to_string(t));
  }
}

BOOST_AUTO_TEST_CASE(random_scales_against_brute_force) {
  random_scales<1, Real>(1, 300);
  random_scales<2, Real>(2, 300);
  random_scales<3, Real>(3, 300);
  random_scales<1, double>(4, 300);
  random_scales<2, double>(5, 300);
  random_scales<3, double>(6, 300);
}

// Lists for chosen targets only: identical to the full lists there, empty elsewhere.
BOOST_AUTO_TEST_CASE(targets_only) {
  auto set = mfv::lattice<2, Real>({25, 25}, 0.1L, mfv::Vec<2, Real>::Zero());
  mfv::perturb(set, 0.03L, 8);
  const std::vector<mfv::Index> targets{0, 312, 624, 100};
  const auto all = mfv::find_neighbors<2, Real>(set.positions, 0.27L);
  const auto some = mfv::find_neighbors_of<2, Real>(set.positions, 0.27L, targets);
  for (std::size_t i = 0; i < set.size(); ++i) {
    const bool wanted = std::find(targets.begin(), targets.end(), static_cast<mfv::Index>(i)) != targets.end();
    const auto a = all.of(i), b = some.of(i);
    if (wanted) BOOST_TEST(std::vector<mfv::Index>(a.begin(), a.end()) == std::vector<mfv::Index>(b.begin(), b.end()), boost::test_tools::per_element());
    else BOOST_TEST(b.size() == 0u);
  }
  BOOST_CHECK_THROW((mfv::find_neighbors_of<2, Real>(set.positions, 0.27L, std::vector<mfv::Index>{9999})), mfv::InputError);
}

// Per-particle radii, every mode: the cell search (gather by cells, scatter its transpose, mean
// and average from the union) and the targets-only search equal the O(N^2) pair test, list for
// list. Radii on a lattice's distances put many pairs exactly at a pair radius; graded radii
// (ratio 8 across the set) make the coarse end reach several cells.
template <int Dim, typename S>
void variable_radii(std::uint64_t seed) {
  std::array<int, Dim> counts;
  counts.fill(Dim == 1 ? 120 : Dim == 2 ? 18 : 8);
  auto set = mfv::lattice<Dim, S>(counts, S(0.125), mfv::Vec<Dim, S>::Zero());
  const std::size_t n = set.size();
  for (const bool perturbed : {false, true}) {
    if (perturbed) mfv::perturb(set, S(0.03), seed);
    mfv::SplitMix64 rng(seed);
    std::vector<S> tied(n), graded(n);
    for (std::size_t j = 0; j < n; ++j) {
      tied[j] = S(0.125) * S(1 + rng.next() % 3);  // 1, 2 or 3 dx: distances of the lattice
      graded[j] = S(0.15) * std::pow(S(8), set.positions[j][0] / S(counts[0] * 0.125));
    }
    std::vector<mfv::Index> targets;
    for (std::size_t j = 0; j < n; j += 7) targets.push_back(static_cast<mfv::Index>(j));
    for (const auto* radii : {&tied, &graded})
      for (const mfv::HMode mode : mfv::all_h_modes) {
        const auto fast = mfv::find_neighbors<Dim, S>(set.positions, *radii, mode);
        const auto slow = mfv::find_neighbors_brute_force<Dim, S>(set.positions, *radii, mode);
        const auto some = mfv::find_neighbors_of<Dim, S>(set.positions, *radii, mode, targets);
        BOOST_TEST_CONTEXT(Dim << "D " << (perturbed ? "perturbed" : "lattice") << ", " << (radii == &tied ? "tied" : "graded")
                               << " radii, " << mfv::to_string(mode)) {
          BOOST_TEST(fast.offsets == slow.offsets, boost::test_tools::per_element());
          BOOST_TEST(fast.indices == slow.indices, boost::test_tools::per_element());
          std::size_t asymmetric = 0;
          for (std::size_t i = 0; i < n; ++i) {
            const auto a = slow.of(i), b = some.of(i);
            const bool wanted = i % 7 == 0;
            if (wanted) BOOST_TEST(std::vector<mfv::Index>(a.begin(), a.end()) == std::vector<mfv::Index>(b.begin(), b.end()), boost::test_tools::per_element());
            else BOOST_TEST(b.size() == 0u);
            for (const mfv::Index j : a) {
              const auto back = slow.of(j);
              asymmetric += !std::binary_search(back.begin(), back.end(), static_cast<mfv::Index>(i));
            }
          }
          // Only gather and scatter relations are asymmetric, and with unequal radii they are.
          if (mfv::symmetric(mode)) BOOST_TEST(asymmetric == 0u);
          else BOOST_TEST(asymmetric > 0u);
        }
      }
  }
}

BOOST_AUTO_TEST_CASE(variable_radii_against_brute_force) {
  variable_radii<1, Real>(11);
  variable_radii<2, Real>(12);
  variable_radii<3, Real>(13);
  variable_radii<2, double>(14);
  variable_radii<3, double>(15);
  const std::vector<mfv::Vec<1, Real>> pts{mfv::Vec<1, Real>(0), mfv::Vec<1, Real>(1)};
  mfv::test::expect_input_error([&] { (void)mfv::find_neighbors<1, Real>(pts, std::vector<Real>{1, 0}, mfv::HMode::gather); },
                                "neighbour search: the support radius of particle 1 is not positive and finite");
  mfv::test::expect_input_error([&] { (void)mfv::find_neighbors<1, Real>(pts, std::vector<Real>{1}, mfv::HMode::mean); },
                                "neighbour search: 1 radii for 2 particles");
}

// A particle at exactly the support radius is not a neighbour; just inside, it is; every
// particle is its own neighbour; lists are ascending.
BOOST_AUTO_TEST_CASE(support_radius_policy) {
  std::vector<mfv::Vec<1, Real>> pts{mfv::Vec<1, Real>(0), mfv::Vec<1, Real>(3), mfv::Vec<1, Real>(-2.9999L)};
  const auto nb = mfv::find_neighbors<1, Real>(pts, 3);
  BOOST_TEST((std::vector<mfv::Index>(nb.of(0).begin(), nb.of(0).end()) == std::vector<mfv::Index>{0, 2}));
  BOOST_TEST((std::vector<mfv::Index>(nb.of(1).begin(), nb.of(1).end()) == std::vector<mfv::Index>{1}));
  BOOST_CHECK_THROW((mfv::find_neighbors<1, Real>(pts, 0)), mfv::InputError);
  BOOST_CHECK_THROW((mfv::find_neighbors<1, Real>(pts, std::numeric_limits<Real>::infinity())), mfv::InputError);
}

// Full tier: a larger random set.
BOOST_AUTO_TEST_CASE(cell_order_for_any_thread_count) {
  // The cell grid sorts in parallel (per-thread counting sort, then each cell by x, y, z and
  // index). Its order must be the sort by (cell, x, y, z, index), whatever the thread count: checked
  // against std::sort of the same keys, for 1, 2 and 3 threads, on sets large enough that the
  // grid uses several threads, with ties in x (lattices; in 3D in x and y) and without (perturbed).
  const auto check = [](const auto& pts, auto radius, const std::string& what) {
    constexpr int Dim = std::decay_t<decltype(pts[0])>::RowsAtCompileTime;
    using S = std::decay_t<decltype(radius)>;
    std::vector<std::vector<mfv::Index>> orders;
    for (int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      const mfv::CellGrid<Dim, S> grid(std::span<const mfv::Vec<Dim, S>>(pts), radius);
      orders.emplace_back(grid.order().begin(), grid.order().end());
      std::vector<mfv::Index> expected(pts.size());
      std::iota(expected.begin(), expected.end(), mfv::Index{0});
      std::sort(expected.begin(), expected.end(), [&](mfv::Index a, mfv::Index b) {
        const auto &ca = grid.cell(a), &cb = grid.cell(b);
        if (ca[2] != cb[2]) return ca[2] < cb[2];
        if (ca[1] != cb[1]) return ca[1] < cb[1];
        if (ca[0] != cb[0]) return ca[0] < cb[0];
        for (int d = 0; d < Dim; ++d)
          if (pts[a][d] != pts[b][d]) return pts[a][d] < pts[b][d];
        return a < b;
      });
      BOOST_TEST_CONTEXT(what << ", " << threads << " threads") {
        BOOST_TEST(grid.dense());
        BOOST_TEST(orders.back() == expected, boost::test_tools::per_element());
      }
    }
    omp_set_num_threads(omp_get_num_procs());
    BOOST_TEST((orders[0] == orders[1] && orders[0] == orders[2]));
  };
  auto set2 = mfv::lattice<2, double>({150, 150}, 0.01, mfv::Vec<2, double>::Zero());
  check(set2.positions, 0.026, "2D lattice");
  mfv::perturb(set2, 0.002, 5);
  check(set2.positions, 0.026, "2D perturbed");
  auto set3 = mfv::lattice<3, Real>({30, 30, 30}, 0.1L, mfv::Vec<3, Real>::Zero());
  check(set3.positions, 0.26L, "3D lattice, long double");  // ties in x and y: z decides
  mfv::perturb(set3, 0.02L, 6);
  check(set3.positions, 0.26L, "3D perturbed, long double");
}

/// A non-finite `value` at particle i's coordinate `axis` (and, with `later`, an infinity at
/// particle 9999 too): the error names particle i, for one and two threads.
template <typename S>
void check_non_finite_is_named(std::size_t i, int axis, S value, bool later = false) {
  auto set = mfv::lattice<2, S>({100, 100}, S(0.01), mfv::Vec<2, S>::Zero());
  set.positions[i][axis] = value;
  if (later) set.positions[9999][1] = std::numeric_limits<S>::infinity();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    try {
      mfv::find_neighbors<2, S>(set.positions, S(0.02));
      BOOST_TEST(false, "no error for a non-finite coordinate " << double(value) << " at " << i);
    } catch (const mfv::InputError& e) {
      BOOST_TEST(std::string(e.what()) == "neighbour search: particle " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

BOOST_AUTO_TEST_CASE(non_finite_coordinates_are_named) {
  // NaN, +inf and -inf each alone (the grid's finiteness test sums p * 0), in both scalars;
  // and the first of two named.
  check_non_finite_is_named<double>(3, 0, std::nan(""), true);
  check_non_finite_is_named<double>(3, 0, std::nan(""));
  check_non_finite_is_named<double>(9000, 1, std::numeric_limits<double>::infinity());
  check_non_finite_is_named<double>(42, 0, -std::numeric_limits<double>::infinity());
  check_non_finite_is_named<Real>(3, 1, std::numeric_limits<Real>::quiet_NaN());
  check_non_finite_is_named<Real>(9000, 1, std::numeric_limits<Real>::infinity());
  check_non_finite_is_named<Real>(7, 0, -std::numeric_limits<Real>::infinity());
}

BOOST_AUTO_TEST_CASE(large_random_sets, *boost::unit_test::label("full")) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    std::vector<mfv::Vec<3, Real>> pts;
    mfv::SplitMix64 rng(seed);
    for (int k = 0; k < 4000; ++k)
      pts.emplace_back(rng.uniform<Real>() * 5, rng.uniform<Real>() * 2, rng.uniform<Real>());
    expect_same_as_brute_force<3, Real>(pts, 0.3L, "uniform random");
  }
}

namespace {

/// The periodic neighbours by ghost images against the minimum-image brute force: for every
/// original particle, the (original index, offset) pairs of its neighbours over the images
/// equal those of every periodic copy x_j + s L within the radius (s in {-1, 0, 1} per periodic
/// axis), the offsets to round-off of one shift.
template <int Dim>
void periodic_against_brute_force(const std::string& spec, Real radius) {
  std::array<int, Dim> counts;
  counts.fill(Dim == 2 ? 12 : 6);
  auto set = mfv::lattice<Dim, Real>(counts, Real(1) / counts[0], mfv::Vec<Dim, Real>::Zero());
  mfv::perturb(set, Real(0.02), 7);
  for (auto& x : set.positions)  // keep the lattice inside [0, 1)^Dim after the perturbation
    for (int a = 0; a < Dim; ++a) x[a] = std::clamp(x[a], Real(0), std::nextafter(Real(1), Real(0)));
  auto& id = set.set_field("id");
  for (std::size_t j = 0; j < set.size(); ++j) id[j] = static_cast<Real>(j);
  const auto box = mfv::parse_periodic<Dim>(spec, "test");
  const auto ext = mfv::with_periodic_images(set, box, radius, "test");
  const auto nb = mfv::find_neighbors<Dim, Real>(ext.positions, radius);
  const auto& ext_id = ext.field("id");
  std::size_t compared = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    std::vector<std::pair<long, std::vector<long>>> fast, slow;  // (original, offset in units of 1e-12)
    const auto key = [](const mfv::Vec<Dim, Real>& d) {
      std::vector<long> k;
      for (int a = 0; a < Dim; ++a) k.push_back(std::lround(d[a] * Real(1e12)));
      return k;
    };
    for (const auto j : nb.of(i)) fast.emplace_back(std::lround(ext_id[j]), key(ext.positions[j] - set.positions[i]));
    for (std::size_t j = 0; j < set.size(); ++j) {
      // Every copy: shifts counted in base 3 over all axes, those along a non-periodic axis left out.
      int n_shifts = 1;
      for (int a = 0; a < Dim; ++a) n_shifts *= 3;
      for (int code = 0; code < n_shifts; ++code) {
        mfv::Vec<Dim, Real> d = set.positions[j] - set.positions[i];
        bool allowed = true;
        for (int a = 0, c = code; a < Dim; ++a, c /= 3) {
          const int shift = c % 3 - 1;
          allowed = allowed && (shift == 0 || box.periodic[static_cast<std::size_t>(a)]);
          d[a] += shift;
        }
        if (allowed && d.squaredNorm() < radius * radius) slow.emplace_back(static_cast<long>(j), key(d));
      }
    }
    std::sort(fast.begin(), fast.end());
    std::sort(slow.begin(), slow.end());
    BOOST_TEST_CONTEXT(spec << " " << Dim << "D particle " << i) BOOST_TEST((fast == slow));
    compared += slow.size();
  }
  BOOST_TEST(compared > set.size() * 5);
}

}  // namespace

BOOST_AUTO_TEST_CASE(periodic_images_give_the_minimum_image_neighbours) {
  periodic_against_brute_force<2>("x=0:1,y=0:1", Real(0.27));
  periodic_against_brute_force<2>("x=0:1", Real(0.27));  // a channel: periodic in x only
  periodic_against_brute_force<2>("x=0:1,y=0:1", Real(0.7));  // more than half the box: a copy seen twice
  periodic_against_brute_force<3>("x=0:1,y=0:1,z=0:1", Real(0.4));
  periodic_against_brute_force<3>("y=0:1", Real(0.4));
}

BOOST_AUTO_TEST_CASE(periodic_box_errors) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const mfv::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  BOOST_TEST(message([] { mfv::parse_periodic<2>("z=0:1", "--periodic"); }).find("'z' is not an axis of the 2D particles") != std::string::npos);
  BOOST_TEST(message([] { mfv::parse_periodic<2>("x=1:0", "--periodic"); }).find("the upper bound must exceed the lower") != std::string::npos);
  BOOST_TEST(message([] { mfv::parse_periodic<2>("x=0:1,x=0:2", "--periodic"); }).find("axis x given twice") != std::string::npos);
  BOOST_TEST(message([] { mfv::parse_periodic<1>("x0:1", "--periodic"); }).find("is not AXIS=LO:HI") != std::string::npos);
  auto set = mfv::lattice<1, Real>({4}, Real(0.25), mfv::Vec<1, Real>::Zero());
  const auto box = mfv::parse_periodic<1>("x=0:0.75", "--periodic");
  BOOST_TEST(message([&] { mfv::with_periodic_images(set, box, Real(0.3), "p.csv"); })
                 .find("p.csv: particle 3 lies outside the periodic box: x = 0.75 is not in [0, 0.75)") != std::string::npos);
  const auto wide = mfv::parse_periodic<1>("x=0:1", "--periodic");
  BOOST_TEST(message([&] { mfv::with_periodic_images(set, wide, Real(1), "p.csv"); }).find("is not below the box length 1") !=
             std::string::npos);
}

// No points: every search returns no lists (a rank of a decomposed study may hold none), with a
// fixed radius or per-particle radii in every mode, for all particles or for (no) targets.
BOOST_AUTO_TEST_CASE(no_points_no_lists) {
  const std::vector<mfv::Vec<2, Real>> none;
  const std::vector<Real> radii;
  const std::span<const mfv::Index> no_targets;
  const auto fixed = mfv::find_neighbors<2, Real>(none, Real(0.1));
  const auto fixed_of = mfv::find_neighbors_of<2, Real>(none, Real(0.1), no_targets);
  BOOST_TEST(fixed.size() == 0u);
  BOOST_TEST(fixed_of.size() == 0u);
  for (const auto mode : mfv::all_h_modes) {
    const auto all = mfv::find_neighbors<2, Real>(none, radii, mode);
    const auto of = mfv::find_neighbors_of<2, Real>(none, radii, mode, no_targets);
    BOOST_TEST(all.size() == 0u, mfv::to_string(mode));
    BOOST_TEST(of.size() == 0u, mfv::to_string(mode));
  }
}
