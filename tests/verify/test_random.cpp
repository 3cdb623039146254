// No false alarms: the built-in schemes pass the reproduction and moment checks on seeded random
// configurations (1000 in the full tier; `mfverify random --count 100` in the quick CLI tests).
#define BOOST_TEST_MODULE random_configs
#include "test_support.hpp"

#include "mfv/verify/runner/random_configs.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/runner/runner.hpp"

BOOST_TEST_DONT_PRINT_LOG_VALUE(mfv::verify::CheckStatus)

namespace {
mfv::verify::TolerancePolicy policy() {
  return mfv::verify::load_tolerances(mfv::test::source_path("reference/tolerances.toml"));
}
}  // namespace

BOOST_AUTO_TEST_CASE(the_seed_fixes_the_configurations) {
  const auto a = mfv::verify::random_suite(50, 7, {}, policy());
  const auto b = mfv::verify::random_suite(50, 7, {}, policy());
  const auto c = mfv::verify::random_suite(50, 8, {}, policy());
  BOOST_TEST(a.cases.size() == 50u);
  std::size_t same = 0, dims[4] = {0, 0, 0, 0}, with_interface = 0;
  for (std::size_t k = 0; k < 50; ++k) {
    BOOST_TEST(mfv::verify::describe_case(a.cases[k]) == mfv::verify::describe_case(b.cases[k]));
    same += mfv::verify::describe_case(a.cases[k]) == mfv::verify::describe_case(c.cases[k]);
    ++dims[a.cases[k].dimension];
    with_interface += a.cases[k].interface.has_value();
  }
  BOOST_TEST(same == 0u);
  BOOST_TEST(dims[1] > 5u);
  BOOST_TEST(dims[2] > 5u);
  BOOST_TEST(dims[3] > 5u);
  BOOST_TEST(with_interface > 15u);
  BOOST_TEST(a.schemes.size() == mfv::scheme_names().size());
}

BOOST_AUTO_TEST_CASE(no_false_alarm_on_1000_configurations, *boost::unit_test::label("full")) {
  const auto suite = mfv::verify::random_suite(1000, 20261215, {}, policy());
  const auto r = mfv::verify::run_suite(suite, {});
  BOOST_TEST(r.checks.size() > 100000u);
  std::size_t bad = 0;
  for (const auto& c : r.checks)
    if (c.status != mfv::verify::CheckStatus::pass && ++bad <= 20) BOOST_TEST_MESSAGE(c.id << ": " << c.message);
  BOOST_TEST(bad == 0u);
}
