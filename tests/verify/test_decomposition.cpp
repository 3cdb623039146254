// Error decomposition total = smoothing + discretisation, and the discrete operators converging
// to their continuous limits as dx/h -> 0 at fixed h (interior and free boundary).
#define BOOST_TEST_MODULE decomposition
#include "test_support.hpp"

#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/studies/decomposition.hpp"

namespace {
mfv::verify::FieldSpec poly(const std::string& text) {
  mfv::verify::FieldSpec f;
  f.everywhere = text;
  return f;
}
}  // namespace

// At the free boundary x = 0 of the half-line, the continuous Shepard value of f = 3 + 2x is
// f(0) + 2 M1/M0 = 3 + 2 (7h/15) (cubic: M0 = 1/2, M1 = 7h/30). The discrete Shepard value on the
// lattice x_j = j dx (V = dx) converges to it: its sum is a midpoint rule over [-dx/2, inf), so
// the error falls like dx (measured order printed, expected 1).
BOOST_AUTO_TEST_CASE(shepard_at_the_free_boundary_converges_to_the_truncated_moment) {
  const long double h = 0.3L;
  const long double limit = 3 + 2 * 7 * h / 15;
  std::vector<double> dx, err;
  for (int level = 1; level <= 7; ++level) {
    const long double d = h / std::ldexp(1.0L, level);
    const int n = static_cast<int>(std::lround(3 / d)) + 1;
    auto set = mfv::lattice<1, long double>({n}, d, mfv::Vec<1, long double>::Zero());
    mfv::sample_field(set, "f", mfv::PiecewisePolynomial<1, long double>(mfv::Polynomial<1, long double>::parse("3 + 2*x")), false);
    mfv::EvaluationRequest req;
    req.targets = {0};
    const auto ev = mfv::evaluate(*mfv::make_scheme<1, long double>("shepard"), set, mfv::Kernel::from_name("cubic"), h, req,
                                  mfv::default_cond_max<long double>());
    dx.push_back(static_cast<double>(d));
    err.push_back(static_cast<double>(std::fabs(ev.value(0, 0) - limit)));
  }
  const double order = mfv::verify::fitted_order(dx, err, 1e-15);
  BOOST_TEST_MESSAGE("discrete Shepard at x = 0 vs the continuous limit 3 + 14h/15: errors " << err.front() << " .. " << err.back()
                     << ", fitted order " << order);
  BOOST_TEST(err.back() < err.front() / 50);
  BOOST_TEST(order > 0.9);
  BOOST_TEST(order < 1.1);
}

// Convergence to the continuous form of the same lattice's domain (its cells), at fixed h. At
// the free boundary like dx^2 (a midpoint rule cut at a cell face); in the interior much faster
// (the lattice sum of a smooth compactly supported integrand aliases like (dx/h)^(s+2) or better).
// With h/dx an integer the cubic spline's knots fall on lattice points and its interior sums of
// cubic fields are exact to round-off (measured 1e-15 at every level), so the studies use
// h/dx = 1.3 * 2^k. Measured orders are printed; bands have one unit of slack.
BOOST_AUTO_TEST_CASE(discrete_converges_to_continuous) {
  const auto study = mfv::verify::discretisation_convergence<1>("cspm", "cubic", 0.3, 3.0, 2.6, 6, poly("1 + x + 2*x^2 - x^3"),
                                                                {1e-12, 1e-14});
  BOOST_TEST_MESSAGE(study.report);
  BOOST_TEST(study.boundary_order > 1.5);
  BOOST_TEST(study.boundary_order < 3);
  BOOST_TEST(study.interior_order > 3);
  BOOST_TEST(study.levels.back().boundary < study.levels.front().boundary / 100);
  const auto study2 = mfv::verify::discretisation_convergence<2>("shepard", "wendland-c4", 0.25, 1.0, 5.2, 4, poly("1 + x*y + y^2"),
                                                                 {1e-11, 1e-13});
  BOOST_TEST_MESSAGE(study2.report);
  BOOST_TEST(study2.boundary_order > 1.5);
  BOOST_TEST(study2.boundary_order < 3);
  BOOST_TEST(study2.levels.back().interior < study2.levels.front().interior / 100);
}

// total = smoothing + discretisation at every particle; a scheme that reproduces the field has
// neither error (to the quadrature tolerance and round-off), one that does not has both.
BOOST_AUTO_TEST_CASE(decomposition_identity_and_exact_cases) {
  auto set = mfv::lattice<2, long double>({12, 12}, 0.1L, mfv::Vec<2, long double>::Zero());
  mfv::perturb(set, 0.02L, 4);
  const auto [lo, hi] = mfv::verify::cell_box<2>(set);
  std::vector<mfv::Index> targets{0, 5, 66, 143};
  const auto exact = mfv::verify::decompose<2>(set, "rsph2", "cubic", 0.15L, lo, hi, nullptr, poly("1 + x - y + x*y + 3*y^2"),
                                               targets, {1e-12, 1e-14});
  for (const auto& r : exact) {
    BOOST_TEST_CONTEXT("rsph2 particle " << r.particle << " " << r.output << ": " << r.status) {
      BOOST_TEST(r.status == "ok");
      BOOST_TEST(std::fabs(r.smoothing) < 1e-9);
      BOOST_TEST(std::fabs(r.discretisation) < 1e-9);
      BOOST_TEST(std::fabs(r.total - (r.smoothing + r.discretisation)) < 1e-12);
    }
  }
  const auto inexact = mfv::verify::decompose<2>(set, "cspm", "cubic", 0.15L, lo, hi, nullptr, poly("x^2 + y^3"), targets,
                                                 {1e-12, 1e-14});
  double smoothing = 0, discretisation = 0;
  for (const auto& r : inexact) {
    BOOST_TEST(std::fabs(r.total - (r.smoothing + r.discretisation)) < 1e-12 * (1 + std::fabs(r.total)));
    smoothing = std::max(smoothing, std::fabs(r.smoothing));
    discretisation = std::max(discretisation, std::fabs(r.discretisation));
  }
  BOOST_TEST(smoothing > 1e-3);
  BOOST_TEST(discretisation > 1e-4);
}

// An operator's decomposition from its components': the divergence of cspm for u = (x^2 + y,
// sin(y)) is d_x of the first component's decomposition plus d_y of the second's, row by row
// (exact, discrete and continuous values; the errors recomputed from them, the identity total =
// smoothing + discretisation kept); rsph2's Laplacian of a quadratic (the trace of its second
// derivatives) has no smoothing or discretisation error. Mismatched rows are refused.
BOOST_AUTO_TEST_CASE(operator_columns_from_component_decompositions) {
  auto set = mfv::lattice<2, long double>({10, 10}, 0.1L, mfv::Vec<2, long double>::Zero());
  mfv::perturb(set, 0.02L, 4);
  const auto [lo, hi] = mfv::verify::cell_box<2>(set);
  const std::vector<mfv::Index> targets{0, 44, 99};
  const mfv::quadrature::Tolerance tol{1e-12, 1e-14};
  const auto outputs = mfv::make_scheme<2, long double>("cspm")->outputs();  // value, d_x, d_y
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.name);
  const auto u = mfv::verify::decompose<2>(set, "cspm", "cubic", 0.15L, lo, hi, nullptr, poly("x^2 + y"), targets, tol);
  const auto v = mfv::verify::decompose<2>(set, "cspm", "cubic", 0.15L, lo, hi, nullptr, poly("sin(y)"), targets, tol);
  const auto div_columns = mfv::operator_columns<2>("cspm", outputs, mfv::Operator::divergence);
  const auto div = mfv::verify::combine_decomposition(div_columns, names, {u, v});
  BOOST_REQUIRE(div.size() == targets.size());
  for (std::size_t p = 0; p < targets.size(); ++p) {
    const auto& r = div[p];
    const auto& du = u[p * 3 + 1];  // d_x of u
    const auto& dv = v[p * 3 + 2];  // d_y of v
    BOOST_TEST(r.output == "div");
    BOOST_TEST(r.particle == targets[p]);
    BOOST_TEST((r.exact == du.exact + dv.exact));
    BOOST_TEST((r.discrete == du.discrete + dv.discrete));
    BOOST_TEST(r.continuous == du.continuous + dv.continuous);
    BOOST_TEST(std::fabs(r.total - (r.smoothing + r.discretisation)) < 1e-12 * (1 + std::fabs(r.total)));
    const long double x = set.positions[targets[p]][0], y = set.positions[targets[p]][1];
    BOOST_TEST(std::fabs(static_cast<double>(r.exact - (2 * x + std::cos(y)))) < 1e-15);
  }
  const auto rsph2 = mfv::make_scheme<2, long double>("rsph2")->outputs();
  std::vector<std::string> rnames;
  for (const auto& o : rsph2) rnames.push_back(o.name);
  const auto q = mfv::verify::decompose<2>(set, "rsph2", "cubic", 0.15L, lo, hi, nullptr, poly("x^2 + 3*x*y - y^2"), targets, tol);
  const auto lap = mfv::verify::combine_decomposition(mfv::operator_columns<2>("rsph2", rsph2, mfv::Operator::laplacian), rnames, {q});
  for (const auto& r : lap) {
    BOOST_TEST(r.status == "ok");
    BOOST_TEST(std::fabs(static_cast<double>(r.exact)) == 0.0);  // lap (x^2 + 3xy - y^2) = 0
    BOOST_TEST(std::fabs(r.smoothing) < 1e-9);
    BOOST_TEST(std::fabs(r.discretisation) < 1e-9);
  }
  BOOST_CHECK_THROW(mfv::verify::combine_decomposition(div_columns, names, {u, std::vector<mfv::verify::DecompositionRow>(u.begin(), u.end() - 3)}),
                    std::invalid_argument);
}
