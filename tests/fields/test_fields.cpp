// Polynomial test fields: parser, exact derivatives, piecewise-by-side fields, seed functions.
#define BOOST_TEST_MODULE fields
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/fields/polynomial.hpp"

namespace {
using mfv::Real;
using P2 = mfv::Polynomial<2, Real>;
}  // namespace

BOOST_AUTO_TEST_CASE(parse_and_differentiate) {
  const auto p = P2::parse("3*x^2*y - 2.5*x + 1 + y^3");
  const mfv::Vec<2, Real> x(2, -1);
  BOOST_TEST(p.value(x) == 3 * 4 * -1 - 5 + 1 - 1);
  BOOST_TEST(p.derivative({1, 0}, x) == 6 * 2 * -1 - 2.5L);  // 6xy - 2.5
  BOOST_TEST(p.derivative({1, 1}, x) == 12);                 // 6x
  BOOST_TEST(p.derivative({0, 2}, x) == -6);                 // 6y
  BOOST_TEST(p.derivative({3, 0}, x) == 0);
  BOOST_TEST(p.degree() == 3);
  BOOST_TEST(P2::parse(p.to_string()).value(x) == p.value(x));
  BOOST_TEST(P2::parse("-x").value(x) == -2);
  BOOST_TEST(P2::parse("1e-3*y").value(x) == -1e-3L);
}

BOOST_AUTO_TEST_CASE(parse_errors) {
  const auto fails = [](const std::string& text, const std::string& what) {
    bool thrown = false;
    try {
      P2::parse(text);
    } catch (const mfv::InputError& e) {
      thrown = std::string(e.what()).find(what) != std::string::npos;
      BOOST_TEST_CONTEXT(e.what()) BOOST_TEST(thrown);
    }
    BOOST_TEST_CONTEXT(text) BOOST_TEST(thrown);
  };
  fails("", "empty expression");
  fails("x +", "expected a number or a variable");
  fails("2x", "expected '+' or '-' at character 2");
  fails("z^2", "variable 'z' in a 2D field");
  fails("x^-1", "expected an exponent between 0 and 64");
  fails("tan(x)", "unexpected 't'");
}

BOOST_AUTO_TEST_CASE(piecewise_and_seed_functions) {
  const auto f = mfv::seed_function<1, Real>("eq30");
  const mfv::Vec<1, Real> x(11);
  BOOST_TEST(f.derivative({0}, x, 1) == 231);
  BOOST_TEST(f.derivative({1}, x, 1) == 32);
  BOOST_TEST(f.derivative({0}, x, 0) == 11);
  BOOST_CHECK_THROW(f.derivative({0}, x, 2), mfv::InputError);
  const auto cubic = mfv::seed_function<1, Real>("eq31");
  BOOST_TEST(cubic.derivative({1}, x, 1) == 583);
  const auto eq33 = mfv::seed_function<2, Real>("eq33");
  BOOST_TEST(eq33.derivative({0, 0}, mfv::Vec<2, Real>(0, 1), 1) == 11);
  BOOST_CHECK_THROW((mfv::seed_function<2, Real>("eq30")), mfv::InputError);
  mfv::ParticleSet<1, Real> set;
  set.add(x, 1, 1);
  mfv::sample_field(set, "q", f, true);
  BOOST_TEST(set.field("q")[0] == 231);
  BOOST_TEST(set.field("q_x")[0] == 32);
}

// sin, cos and exp factors: exact derivatives against finite differences of the value, mixed
// with monomials of the same variable (Leibniz).
BOOST_AUTO_TEST_CASE(transcendental_factors) {
  const auto p = P2::parse("sin(2*x + 0.5)*y^2 + x^2*exp(-0.7*x)*cos(3*y - 1) - 4");
  BOOST_TEST(p.degree() == P2::not_a_polynomial);
  const mfv::Vec<2, Real> x(0.3L, -0.8L);
  const Real step = 1e-4L;
  for (const auto& a : mfv::taylor_basis<2>(3)) {
    if (mfv::degree<2>(a) == 0) continue;
    auto lower = a;
    const int axis = lower[0] > 0 ? 0 : 1;
    --lower[static_cast<std::size_t>(axis)];
    const auto at = [&](Real s) {
      mfv::Vec<2, Real> y = x;
      y[axis] += s;
      return p.derivative(lower, y);
    };
    const Real fd = (at(-2 * step) - 8 * at(-step) + 8 * at(step) - at(2 * step)) / (12 * step);
    BOOST_TEST_CONTEXT(mfv::derivative_name<2>(a)) BOOST_TEST(std::fabs(fd - p.derivative(a, x)) < 1e-11L * (1 + std::fabs(fd)));
  }
  BOOST_TEST(std::fabs(P2::parse(p.to_string()).value(x) - p.value(x)) < 1e-17L);
  BOOST_CHECK_THROW(P2::parse("sin(x*y)"), mfv::InputError);
  BOOST_CHECK_THROW(P2::parse("exp(2*z)"), mfv::InputError);
}
