// The checks of the default suite that guard the reference library itself: the sides check
// fails on a wrong side and on too few ties, the neighbour check counts the pairs a lattice has,
// the conditioning check holds with the policy's tolerance and fails without one, the precision
// check runs both double paths, and the new check types refuse keys they do not take.
#define BOOST_TEST_MODULE library_checks
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/conditioning.hpp"
#include "mfv/verify/checks/neighbors.hpp"
#include "mfv/verify/checks/sides.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <filesystem>
#include <fstream>
#include <string>

BOOST_TEST_DONT_PRINT_LOG_VALUE(mfv::verify::CheckStatus)

using mfv::Real;
using mfv::verify::CheckStatus;

namespace {

/// A 9 x 9 lattice of spacing 1/8 and the half-space x + y >= 1 through 9 of its points.
mfv::verify::CaseSpec tie_case() {
  mfv::verify::CaseSpec c;
  c.name = "ties";
  c.generator = "lattice";
  c.dimension = 2;
  c.count = {9, 9};
  c.dx = 0.125L;
  c.interface = mfv::verify::InterfaceSpec{};
  c.interface->type = "halfspace";
  c.interface->normal = {1, 1};
  c.interface->offset = 1;
  return c;
}

std::string write_suite(const std::string& name, const std::string& checks) {
  const auto path = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << "name = \"t\"\ntolerances = \"" << mfv::test::source_path("reference/tolerances.toml")
                      << "\"\n[[case]]\nname = \"c\"\ngenerator = \"lattice\"\ndimension = 1\ncount = 8\ndx = 0.1\n"
                         "kernels = [\"cubic\"]\nh = 0.15\n"
                      << checks;
  return path.string();
}

}  // namespace

BOOST_AUTO_TEST_CASE(sides_check_counts_ties_and_catches_a_wrong_side) {
  const auto spec = tie_case();
  const auto interface = mfv::verify::make_interface<2>(*spec.interface);
  auto particles = mfv::verify::case_particles<2>(spec, interface.get());
  const auto ok = mfv::verify::sides_check<2>(spec, interface.get(), particles, 9);
  BOOST_TEST(ok.status == CheckStatus::pass, ok.message);
  BOOST_TEST(ok.message.find("81 particles, 9 on the interface") != std::string::npos, ok.message);
  // Ten ties asked for, nine present.
  BOOST_TEST(mfv::verify::sides_check<2>(spec, interface.get(), particles, 10).status == CheckStatus::fail);
  // The tie at (0.5, 0.5) (row 4 * 9 + 4) labelled as the geometry module would with n.x > offset.
  particles.sides[40] = 0;
  const auto wrong = mfv::verify::sides_check<2>(spec, interface.get(), particles, 9);
  BOOST_TEST(wrong.status == CheckStatus::fail);
  BOOST_TEST(wrong.message.find("particle 40 at (0.5, 0.5), on the interface, has side 0, the predicate gives 1") != std::string::npos,
             wrong.message);
  auto no_interface = spec;
  no_interface.interface.reset();
  BOOST_CHECK_THROW(mfv::verify::sides_check<2>(no_interface, nullptr, particles, 0), mfv::InputError);
}

BOOST_AUTO_TEST_CASE(neighbour_check_counts_the_pairs_of_a_lattice) {
  // 5 points of spacing 1, radius 1.5: each has itself and its one or two adjacent points.
  mfv::ParticleSet<1, Real> p;
  for (int i = 0; i < 5; ++i) p.add(mfv::Vec<1, Real>(Real(i)), 1);
  const auto r = mfv::verify::neighbors_check<1>("line", "cubic", p, 1.5L);
  BOOST_TEST(r.size() == 2u);
  for (const auto& c : r) {
    BOOST_TEST(c.status == CheckStatus::pass, c.message);
    BOOST_TEST(c.message.find("5 particles, 13 pairs") != std::string::npos, c.message);
  }
  BOOST_TEST(r[0].id == "neighbors/line/cubic/long-double");
  BOOST_TEST(r[1].id == "neighbors/line/cubic/double");
}

BOOST_AUTO_TEST_CASE(conditioning_check_holds_and_its_condition_numbers_are_compared) {
  const auto policy = mfv::verify::load_tolerances(mfv::test::source_path("reference/tolerances.toml"));
  const auto r = mfv::verify::conditioning_checks(policy.conditioning);
  BOOST_TEST(r.size() == 15u);
  for (const auto& c : r) BOOST_TEST(c.status == CheckStatus::pass, c.id << ": " << c.message);
  // With no tolerance, a reported condition number that is not bit-exact fails: the comparison
  // is made (at least one of the ten non-singular targets carries round-off).
  auto none = policy.conditioning;
  none.relative = 0;
  std::size_t failed = 0;
  for (const auto& c : mfv::verify::conditioning_checks(none)) failed += c.status == CheckStatus::fail;
  BOOST_TEST(failed > 0u);
}

BOOST_AUTO_TEST_CASE(precision_check_runs_both_double_paths) {
  const auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::RunOptions o;
  o.filters = {"precision/2d-perturbed/cubic/cspm"};
  const auto r = mfv::verify::run_suite(suite, o);
  std::size_t generic = 0, batch = 0;
  for (const auto& c : r.checks) {
    BOOST_TEST(c.status == CheckStatus::pass, c.id << ": " << c.message);
    generic += c.id.find("/double-generic/") != std::string::npos;
    batch += c.id.find("/double-batch/") != std::string::npos;
  }
  // value, d_x, d_y in each of the case's four classes (interior-perturbed, boundary, corner, interface)
  BOOST_TEST(generic == 12u);
  BOOST_TEST(batch == 12u);
}

BOOST_AUTO_TEST_CASE(new_check_types_refuse_keys_they_do_not_take) {
  const auto refused = [](const std::string& name, const std::string& check, const std::string& text) {
    try {
      (void)mfv::verify::load_suite(write_suite(name, check));
    } catch (const mfv::InputError& e) {
      BOOST_TEST(std::string(e.what()).find(text) != std::string::npos, e.what());
      return;
    }
    BOOST_ERROR("accepted: " + check);
  };
  refused("sides", "[[check]]\ntype = \"sides\"\nschemes = [\"cspm\"]\n", "key 'schemes': does not apply to a sides check");
  refused("conditioning", "[[check]]\ntype = \"conditioning\"\ncases = [\"c\"]\n", "key 'cases': does not apply to a conditioning check");
  refused("neighbors", "[[check]]\ntype = \"neighbors\"\nschemes = [\"sph\"]\n", "key 'schemes': does not apply to a neighbors check");
  refused("ties", "[[check]]\ntype = \"sides\"\nties = -1\n", "ties");
}
