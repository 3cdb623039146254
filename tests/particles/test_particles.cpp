// Particle CSV contract (strict parser, round trip, errors naming file/line/column) and the
// generators.
#define BOOST_TEST_MODULE particles
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/particles/generators.hpp"

#include <array>
#include <set>

namespace {
using mfv::Real;
using mfv::InputError;

/// Expects parse_particle_csv<Dim> to throw an InputError whose message contains `what`.
template <int Dim = 1>
void expect_error(const std::string& text, const std::string& what) {
  BOOST_TEST_CONTEXT("input:\n" << text) {
    bool thrown = false;
    try {
      mfv::parse_particle_csv<Dim, Real>(text, "P.csv");
    } catch (const InputError& e) {
      thrown = true;
      BOOST_TEST_CONTEXT("message: " << e.what())
      BOOST_TEST(std::string(e.what()).find(what) != std::string::npos);
    }
    BOOST_TEST(thrown);
  }
}
}  // namespace

BOOST_AUTO_TEST_SUITE(csv)

BOOST_AUTO_TEST_CASE(reads_the_contract) {
  const std::string text =
      "\xEF\xBB\xBF# a comment\r\n"
      "x, y ,mass,density,side,f,f_x,f_y\r\n"
      "\r\n"
      "  # indented comment\n"
      "0.1,0.2,2,4,1,3.5,1,2\n"
      "-1e-3,+5,1,1,-2,0,0,0\n";
  const auto set = mfv::parse_particle_csv<2, Real>(text, "P.csv");
  BOOST_TEST(set.size() == 2u);
  BOOST_TEST(set.positions[0][0] == 0.1L);
  BOOST_TEST(set.positions[1][1] == 5.0L);
  BOOST_TEST(set.volumes[0] == 0.5L);
  BOOST_TEST(set.sides[1] == -2);
  BOOST_TEST((set.field_names == std::vector<std::string>{"f", "f_x", "f_y"}));
  BOOST_TEST(set.field("f")[0] == 3.5L);
  BOOST_TEST(mfv::particle_csv_dimension(text, "P.csv") == 2);
}

// Numbers are read at full long double precision (not through double): 0.1L != 0.1.
BOOST_AUTO_TEST_CASE(full_precision_and_round_trip) {
  const auto set = mfv::parse_particle_csv<1, Real>("x,volume,f\n0.1,1,0.3333333333333333333333\n", "P.csv");
  BOOST_TEST(set.positions[0][0] == 0.1L);
  BOOST_TEST(set.positions[0][0] != static_cast<Real>(0.1));
  BOOST_TEST(set.field("f")[0] == 1.0L / 3);
  // Shortest round-trip formatting reads back to the same bits, for awkward values too.
  auto perturbed = mfv::lattice<3, Real>({4, 3, 2}, 0.1L, mfv::Vec<3, Real>(-1, 0.5L, 2));
  mfv::perturb(perturbed, 0.03L, 99);
  perturbed.set_field("f")[3] = 1.0L / 3;
  perturbed.sides[2] = 7;
  const auto back = mfv::parse_particle_csv<3, Real>(mfv::format_particle_csv(perturbed), "round-trip");
  BOOST_TEST(back.size() == perturbed.size());
  for (std::size_t j = 0; j < back.size(); ++j) {
    BOOST_TEST((back.positions[j] == perturbed.positions[j]));
    BOOST_TEST(back.volumes[j] == perturbed.volumes[j]);
    BOOST_TEST(back.sides[j] == perturbed.sides[j]);
    BOOST_TEST(back.field("f")[j] == perturbed.field("f")[j]);
  }
  for (const Real v : {0.1L, 1.0L / 3, 230.875L, 1e-300L, -7.25e300L, std::numeric_limits<Real>::min()})
    BOOST_TEST(*mfv::parse_number<Real>(mfv::format_roundtrip(v)) == v);
  BOOST_TEST(mfv::format_roundtrip(231.0L) == "231");
  BOOST_TEST(mfv::format_roundtrip(0.1L) == "0.1");
  // Integers with trailing zeros in full, not "1e+02"; an exponent only beyond the scalar's digits.
  BOOST_TEST(mfv::format_roundtrip(100.0L) == "100");
  BOOST_TEST(mfv::format_roundtrip(-2500.0) == "-2500");
  BOOST_TEST(mfv::format_roundtrip(1e20L) == "100000000000000000000");
  BOOST_TEST(mfv::format_roundtrip(1e21L) == "1e+21");
  BOOST_TEST(mfv::format_roundtrip(1e17) == "1e+17");
  for (const Real v : {100.0L, 2500.0L, 1e20L, 1e21L, 120.5L})
    BOOST_TEST(*mfv::parse_number<Real>(mfv::format_roundtrip(v)) == v);
}

// Every malformed input names the file, the line and (where there is one) the column.
BOOST_AUTO_TEST_CASE(malformed_inputs) {
  expect_error("", "P.csv: empty file: no header row");
  expect_error("# only comments\n", "P.csv: empty file: no header row");
  expect_error("x,volume\n", "P.csv: no particle rows after the header");
  expect_error("y,volume\n1,1\n", "P.csv:1: column 'x': header: missing coordinate column 'x'");
  expect_error("x,f\n1,1\n", "P.csv:1: column 'volume': header: missing column 'volume' (or 'mass' and 'density')");
  expect_error("x,volume,mass,density\n1,1,1,1\n", "give either 'volume' or 'mass' and 'density', not both");
  expect_error("x,mass\n1,1\n", "P.csv:1: column 'density': header: 'mass' given without 'density'");
  expect_error("x,volume,f,f\n1,1,1,1\n", "P.csv:1: column 'f': header: duplicate column name");
  expect_error("x,volume,2f\n1,1,1\n", "P.csv:1: header: invalid column name '2f'");
  expect_error("x,volume,\n1,1,1\n", "P.csv:1: header: invalid column name ''");
  expect_error("x,volume\n1,1\n2,abc\n", "P.csv:3: column 'volume': expected a finite number, got 'abc'");
  expect_error("x,volume\n1,1\n2\n", "P.csv:3: column 'volume': expected 2 cells (as in the header), found 1: the row ends before this column");
  expect_error("x,volume\n1,1,5\n", "P.csv:2: expected 2 cells (as in the header), found 3: cells after the last column 'volume'");
  expect_error("x,volume\nnan,1\n", "P.csv:2: column 'x': expected a finite number, got 'nan' (NaN and infinity are not allowed)");
  expect_error("x,volume\n1,inf\n", "P.csv:2: column 'volume': expected a finite number, got 'inf' (NaN and infinity are not allowed)");
  expect_error("x,volume,f\n1,1,NaN\n", "P.csv:2: column 'f': expected a finite number, got 'NaN' (NaN and infinity are not allowed)");
  expect_error("x,volume\n1,0\n", "P.csv:2: column 'volume': expected a positive number, got '0'");
  expect_error("x,volume\n1,-2\n", "P.csv:2: column 'volume': expected a positive number, got '-2'");
  expect_error("x,mass,density\n1,1,0\n", "P.csv:2: column 'density': expected a positive number, got '0'");
  expect_error("x,volume\n1,\n", "P.csv:2: column 'volume': empty cell, expected a number");
  expect_error("x,volume\n1e99999,1\n", "P.csv:2: column 'x': expected a finite number, got '1e99999'");
  expect_error("x,volume\n1.5.2,1\n", "P.csv:2: column 'x': expected a finite number, got '1.5.2'");
  expect_error("x,volume\n0x10,1\n", "P.csv:2: column 'x': expected a finite number, got '0x10'");
  expect_error("x,volume,side\n1,1,1.5\n", "P.csv:2: column 'side': expected an integer side label, got '1.5'");
  expect_error("x,volume,side\n1,1,99999999999\n", "P.csv:2: column 'side': expected an integer side label");
  expect_error("x,volume\n1,1\n2,1\n1,1\n", "P.csv:4: particle at the same position as the particle on line 2");
  expect_error(std::string("x,volume\n1,1\n2\0,1\n", 17), "P.csv:3: unexpected control character (byte 0)");
  expect_error<2>("x,volume\n1,1\n", "header declares 1 coordinate columns, expected 2");
  expect_error<3>("x,z,volume\n1,1,1\n", "P.csv:1: column 'y': header: column 'z' given without 'y'");
}

BOOST_AUTO_TEST_CASE(missing_file) {
  BOOST_CHECK_EXCEPTION((mfv::read_particle_csv<1, Real>("/nonexistent/P.csv")), InputError, [](const InputError& e) {
    return std::string(e.what()).find("/nonexistent/P.csv: cannot read") == 0;
  });
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(generators)

BOOST_AUTO_TEST_CASE(lattice_layout) {
  const auto set = mfv::lattice<2, Real>({3, 2}, 0.5L, mfv::Vec<2, Real>(1, 2));
  BOOST_TEST(set.size() == 6u);
  BOOST_TEST((set.positions[1] == mfv::Vec<2, Real>(1.5L, 2)));  // x fastest
  BOOST_TEST((set.positions[3] == mfv::Vec<2, Real>(1, 2.5L)));
  BOOST_TEST(set.volumes[0] == 0.25L);
  BOOST_CHECK_THROW((mfv::lattice<1, Real>({0}, 1, mfv::Vec<1, Real>::Zero())), InputError);
  BOOST_CHECK_THROW((mfv::lattice<1, Real>({3}, -1, mfv::Vec<1, Real>::Zero())), InputError);
}

// Seeded: the same seed gives the same bits, another seed other positions; moves stay within
// the amplitude. The first outputs of SplitMix64 are those of its reference implementation.
BOOST_AUTO_TEST_CASE(perturbation_is_seeded_and_bounded) {
  mfv::SplitMix64 reference(1234567);
  BOOST_TEST(reference.next() == 6457827717110365317ull);
  BOOST_TEST(reference.next() == 3203168211198807973ull);
  const auto base = mfv::lattice<3, Real>({5, 5, 5}, 1, mfv::Vec<3, Real>::Zero());
  auto a = base, b = base, c = base;
  mfv::perturb(a, 0.3L, 5);
  mfv::perturb(b, 0.3L, 5);
  mfv::perturb(c, 0.3L, 6);
  bool differs = false;
  for (std::size_t j = 0; j < base.size(); ++j) {
    BOOST_TEST((a.positions[j] == b.positions[j]));
    differs = differs || a.positions[j] != c.positions[j];
    BOOST_TEST((a.positions[j] - base.positions[j]).cwiseAbs().maxCoeff() <= 0.3L);
  }
  BOOST_TEST(differs);
  BOOST_TEST(a.provenance.back().find("seed = 5") != std::string::npos);
}

// A part of a lattice (planes along one axis) is the whole's particles in the whole's order, bit
// for bit, uniform and graded, and its perturbation that of the whole at the same indices.
BOOST_AUTO_TEST_CASE(a_lattice_part_is_the_whole_sliced) {
  for (const Real ratio : {Real(1), Real(1.07)}) {
    const std::array<int, 3> counts{4, 3, 7};
    auto whole = mfv::graded_lattice<3, Real>(counts, 0.25L, ratio, mfv::Vec<3, Real>::Zero());
    mfv::perturb(whole, 0.05L, 9);
    for (const int axis : {0, 2}) {
      std::vector<std::size_t> global;
      const mfv::LatticePart part{axis, 1, 3, &global};
      auto piece = mfv::lattice_part<3, Real>(counts, 0.25L, ratio, mfv::Vec<3, Real>::Zero(), part);
      mfv::perturb_part(piece, 0.05L, 9, std::span<const std::size_t>(global));
      BOOST_TEST_REQUIRE(piece.size() == global.size());
      BOOST_TEST(piece.size() == whole.size() * 2 / static_cast<std::size_t>(counts[static_cast<std::size_t>(axis)]));
      for (std::size_t k = 0; k < piece.size(); ++k) {
        BOOST_TEST_REQUIRE(global[k] < whole.size());
        if (k > 0) BOOST_TEST(global[k] > global[k - 1]);  // the whole's order
        BOOST_TEST((piece.positions[k] == whole.positions[global[k]]));
        BOOST_TEST(piece.volumes[k] == whole.volumes[global[k]]);
      }
    }
  }
  BOOST_CHECK_THROW((mfv::lattice_part<2, Real>({3, 3}, 1, 1, mfv::Vec<2, Real>::Zero(), mfv::LatticePart{1, 2, 4})), InputError);
  BOOST_CHECK_THROW((mfv::lattice_part<2, Real>({3, 3}, 1, 1, mfv::Vec<2, Real>::Zero(), mfv::LatticePart{2, 0, 1})), InputError);
}

namespace {

/// A lattice whose every column tells its particles apart (volume j + 1, side j mod 3, f =
/// 1 / (j + 2)), for checking that a renumbering moves all of them together.
mfv::ParticleSet<2, Real> marked_lattice(const std::array<int, 2>& counts) {
  auto set = mfv::lattice<2, Real>(counts, 1, mfv::Vec<2, Real>::Zero());
  auto& f = set.set_field("f");
  for (std::size_t j = 0; j < set.size(); ++j) {
    set.volumes[j] = Real(j + 1);
    set.sides[j] = static_cast<int>(j % 3);
    f[j] = Real(1) / Real(j + 2);
  }
  return set;
}

/// Whether particle k of `after` is particle perm[k] of `before` in every column.
void check_renumbered(const mfv::ParticleSet<2, Real>& after, const mfv::ParticleSet<2, Real>& before,
                      const std::vector<std::size_t>& perm) {
  BOOST_TEST_REQUIRE(after.size() == perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) {
    const std::size_t j = perm[k];
    BOOST_TEST_REQUIRE(j < before.size());
    BOOST_TEST((after.positions[k] == before.positions[j]));
    BOOST_TEST(after.volumes[k] == before.volumes[j]);
    BOOST_TEST(after.sides[k] == before.sides[j]);
    BOOST_TEST(after.field("f")[k] == before.field("f")[j]);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(shuffle_is_a_seeded_permutation) {
  const auto base = marked_lattice({7, 6});
  auto a = base, b = base, c = base;
  const auto pa = mfv::shuffle(a, 5), pb = mfv::shuffle(b, 5), pc = mfv::shuffle(c, 6);
  BOOST_TEST(pa == pb);
  BOOST_TEST(pa != pc);
  std::vector<bool> seen(base.size(), false);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < pa.size(); ++k) {
    BOOST_TEST_REQUIRE(pa[k] < base.size());
    BOOST_TEST(!seen[pa[k]]);
    seen[pa[k]] = true;
    moved += pa[k] != k;
  }
  check_renumbered(a, base, pa);
  BOOST_TEST(moved > base.size() / 2);
  BOOST_TEST(a.provenance.back().find("seed = 5") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(renumber_moves_every_column_and_refuses_non_permutations) {
  const auto base = marked_lattice({3, 2});
  const std::vector<std::size_t> perm = {5, 3, 1, 4, 2, 0};
  auto a = base;
  mfv::renumber(a, std::span<const std::size_t>(perm), "test order");
  check_renumbered(a, base, perm);
  BOOST_TEST(a.provenance.back() == "test order");
  const auto refused = [&](std::vector<std::size_t> p, const std::string& what) {
    auto b = base;
    BOOST_CHECK_EXCEPTION(mfv::renumber(b, std::span<const std::size_t>(p), "x"), InputError,
                          [&](const InputError& e) { return std::string(e.what()).find(what) != std::string::npos; });
    BOOST_TEST((b.positions == base.positions));  // nothing moved
  };
  refused({0, 1, 2, 3, 4}, "5 entries for 6 particles");
  refused({0, 1, 2, 3, 4, 4}, "entry 5 (4)");
  refused({0, 1, 2, 3, 4, 6}, "entry 5 (6)");
}

BOOST_AUTO_TEST_CASE(seed_layouts) {
  const auto fig4 = mfv::seed::fig4<Real>();
  BOOST_TEST(fig4.size() == 20u);
  BOOST_TEST(fig4.positions[10][0] == 11);  // particle 11
  BOOST_TEST(fig4.sides[9] == 0);
  BOOST_TEST(fig4.sides[10] == 1);
  const auto fig2 = mfv::seed::fig2<Real>(0.25L, -0.5L);
  BOOST_TEST(fig2.positions[10][0] == 11.25L);
  BOOST_TEST(fig2.positions[11][0] == 11.5L);
  BOOST_TEST(fig2.sides[10] == 1);
  BOOST_CHECK_THROW(mfv::seed::fig2<Real>(0.5L, 0), InputError);
  const auto fig5 = mfv::seed::fig5<Real>();
  BOOST_TEST(fig5.size() == 8u);
  BOOST_TEST(fig5.positions[0][0] == 7);
  const auto fig6 = mfv::seed::fig6<Real>(0.4L, 0.3L);
  BOOST_TEST(fig6.positions[7][0] == 8.4L);
  BOOST_TEST(fig6.positions[9][0] == 10.3L);
  BOOST_TEST(fig6.sides[9] == 0);  // material label kept
  BOOST_CHECK_THROW(mfv::seed::fig6<Real>(0, 0), InputError);  // n in (0, 0.5)
  const auto fig8 = mfv::seed::fig8<Real>();
  std::set<Real> xs, ys;
  for (std::size_t j = 0; j < fig8.size(); ++j) {
    xs.insert(fig8.positions[j][0]);
    ys.insert(fig8.positions[j][1]);
    BOOST_TEST(fig8.sides[j] == (fig8.positions[j][0] >= 0 ? 1 : 0));
  }
  BOOST_TEST(ys.size() == 41u);
  BOOST_TEST(xs.size() == 27u);  // 0, 13 positive, 13 negative
  BOOST_TEST(xs.count(0.75L) == 1u);
  BOOST_TEST(xs.count(-4.75L) == 1u);
  BOOST_TEST(*xs.rbegin() == 4.75L);
  BOOST_TEST(fig8.size() == 27u * 41u);
}

BOOST_AUTO_TEST_SUITE_END()
