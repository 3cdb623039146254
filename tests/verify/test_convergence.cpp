// Refinement studies: observed orders against the schemes' claims (two-sided band), SPH's
// gradient not converging on perturbed particles, and the GCI regression data of Celik (2008).
#define BOOST_TEST_MODULE convergence
#include "test_support.hpp"

#include "mfv/verify/studies/convergence.hpp"

#include <cmath>

namespace {

mfv::verify::CaseSpec lattice(int dim, int count, double perturbation, bool interface) {
  mfv::verify::CaseSpec c;
  c.name = std::to_string(dim) + "d-study";
  c.generator = "lattice";
  c.dimension = dim;
  c.count.assign(static_cast<std::size_t>(dim), count);
  c.dx = 1.0L / (count - 1);
  c.perturbation = perturbation;
  c.seed = 17;
  c.kernels = {"cubic"};
  c.h_rule = mfv::verify::CaseSpec::HRule::support_over_dx;
  c.h_value = 3.2L;
  c.classes = mfv::verify::all_particle_classes();
  if (interface) {
    mfv::verify::InterfaceSpec i;
    i.type = "halfspace";
    i.normal.assign(static_cast<std::size_t>(dim), 0);
    i.normal[0] = 1;
    i.offset = 0.6L + 0.5L * c.dx;  // between lattice columns at every level
    i.source = "test";
    c.interface = i;
  }
  return c;
}

mfv::verify::StudyResult study(int dim, const std::string& scheme, const std::string& kernel, int levels, const std::string& field,
                               bool interface = false, int count = 17) {
  mfv::verify::StudySpec s;
  s.base = lattice(dim, count, 0.2, interface);
  s.base.kernels = {kernel};
  s.scheme = scheme;
  s.kernel = kernel;
  s.field.everywhere = interface ? "" : field;
  if (interface) {
    s.field.by_side[0] = field;
    s.field.by_side[1] = field + " + 2 - x*y";
  }
  s.levels = levels;
  return mfv::verify::run_study(s);
}

void expect_interior_orders(const mfv::verify::StudyResult& r) {
  const auto& fits = r.orders.at(mfv::verify::ParticleClass::interior_perturbed);
  for (std::size_t o = 0; o < fits.size(); ++o) {
    BOOST_TEST_MESSAGE(r.spec.scheme << " " << r.dimension << "D " << r.outputs[o] << ": least squares " << fits[o].least_squares
                                     << " (expected " << fits[o].expected << ", levels " << fits[o].first_level << ".."
                                     << r.levels.size() - 1 << ")");
    BOOST_TEST_CONTEXT(r.spec.scheme << " " << r.dimension << "D " << r.outputs[o] << ": " << fits[o].why) {
      BOOST_TEST(fits[o].within_band);
      BOOST_TEST(std::fabs(fits[o].least_squares - fits[o].expected) <= 0.3);
    }
  }
}

const std::string kField2 = "sin(2*x + 0.3)*cos(1.5*y) + exp(0.5*x)*y";

}  // namespace

// rsph-k and rdsph-k on perturbed particles with dx/h fixed: the least-squares order of every
// derivative a in the interior is within 0.3 of k + 1 - |a|.
BOOST_AUTO_TEST_CASE(moment_schemes_converge_at_their_order) {
  expect_interior_orders(study(1, "rsph1", "cubic", 5, "sin(3*x + 0.2) + exp(x)", false, 33));
  expect_interior_orders(study(1, "rsph2", "cubic", 5, "sin(3*x + 0.2) + exp(x)", false, 33));
  expect_interior_orders(study(1, "rsph3", "quintic", 5, "sin(3*x + 0.2) + exp(x)", false, 33));
  expect_interior_orders(study(2, "rsph2", "cubic", 5, kField2));
  expect_interior_orders(study(2, "rdsph2", "cubic", 5, kField2, true));
  expect_interior_orders(study(2, "rdsph1", "cubic", 5, kField2, true));
}

// Plain SPH: on perturbed particles at fixed dx/h the gradient does not converge (expected order
// 0: its claim is degree 0), and the study shows it.
BOOST_AUTO_TEST_CASE(sph_gradient_does_not_converge) {
  const auto r = study(2, "sph", "cubic", 4, kField2);
  const auto& fits = r.orders.at(mfv::verify::ParticleClass::interior_perturbed);
  for (std::size_t o = 1; o < fits.size(); ++o) {
    BOOST_TEST_MESSAGE("sph " << r.outputs[o] << ": least squares " << fits[o].least_squares << ", Linf "
                              << r.levels.front().norms.at(mfv::verify::ParticleClass::interior_perturbed)[o].linf << " .. "
                              << r.levels.back().norms.at(mfv::verify::ParticleClass::interior_perturbed)[o].linf);
    BOOST_TEST(fits[o].expected == 0);
    BOOST_TEST(std::fabs(fits[o].least_squares) < 0.3);
    BOOST_TEST(fits[o].within_band);
  }
  // The two-sided band fails a claim that is too strong: rsph1 claimed third order would be
  // "too slow", and a band is failed by too fast a rate as well.
  auto s = r.spec;
  s.scheme = "rsph1";
  s.expected = {{"value", 3.0}, {"d_x", 0.5}};
  const auto wrong = mfv::verify::run_study(s);
  const auto& w = wrong.orders.at(mfv::verify::ParticleClass::interior_perturbed);
  BOOST_TEST(!w[0].within_band);  // observed ~2, claimed 3: too slow
  BOOST_TEST(!w[1].within_band);  // observed ~1, claimed 0.5: too fast
}

// The operators on a periodic box (the unit square, every particle interior), a lattice jittered
// by 15 % of dx at fixed dx/h: the divergence of rsph2 and the Laplacian of rsph3 converge at
// claim + 1 - |a|; Brookshaw's Laplacian diverges like 1/h (its first-moment term on perturbed
// particles). A field that is not periodic on the box, or a vector field of the wrong size, is
// refused.
BOOST_AUTO_TEST_CASE(periodic_operators) {
  const std::string two_pi = "6.283185307179586";
  mfv::verify::StudySpec s;
  s.base = lattice(2, 16, 0.15, false);
  s.base.dx = 1.0L / 16;
  s.base.periodic = {true, true, false};
  s.kernel = "quintic";
  s.base.kernels = {s.kernel};
  s.levels = 4;
  const auto order = [](const mfv::verify::StudyResult& r) {
    BOOST_REQUIRE(r.orders.size() == 1u);  // interior-perturbed only: no boundary on a periodic box
    const auto& f = r.orders.at(mfv::verify::ParticleClass::interior_perturbed).front();
    BOOST_TEST_MESSAGE(r.spec.scheme << " " << r.outputs.front() << ": least squares " << f.least_squares << " (expected " << f.expected << ")");
    return f;
  };
  auto div = s;
  div.scheme = "rsph2";
  div.op = mfv::Operator::divergence;
  div.components.resize(2);
  div.components[0].everywhere = "sin(" + two_pi + "*x + 0.3)*cos(" + two_pi + "*y)";
  div.components[1].everywhere = "cos(" + two_pi + "*y)*sin(" + two_pi + "*x)";
  const auto d = mfv::verify::run_study(div);
  BOOST_TEST(d.outputs == std::vector<std::string>{"div"});
  BOOST_TEST(d.levels.back().n_particles == 128u * 128u);
  const auto fd = order(d);
  BOOST_TEST(fd.expected == 2);
  BOOST_TEST(fd.within_band);
  auto lap = s;
  lap.op = mfv::Operator::laplacian;
  lap.field.everywhere = "sin(" + two_pi + "*x)*cos(" + two_pi + "*y)";
  lap.scheme = "rsph3";
  const auto fl = order(mfv::verify::run_study(lap));
  BOOST_TEST(fl.expected == 2);
  BOOST_TEST(fl.within_band);
  lap.scheme = "brookshaw";
  const auto fb = order(mfv::verify::run_study(lap));
  BOOST_TEST(fb.expected == -1);
  BOOST_TEST(fb.least_squares < -0.6);
  auto not_periodic = lap;
  not_periodic.field.everywhere = "sin(3*x)";
  mfv::test::expect_input_error([&] { mfv::verify::run_study(not_periodic); }, "is not periodic on the box");
  auto short_vector = div;
  short_vector.components.pop_back();
  mfv::test::expect_input_error([&] { mfv::verify::run_study(short_vector); }, "expected 2 field components");
}

// The regression data of Celik et al. (2008), Table 1 (docs/mathematics.md, "Grid Convergence Index"):
// N = 18000, 8000, 4500 cells in 2D (h ~ N^-1/2), phi = 6.063, 5.972, 5.863 -> p = 1.534, phi_ext = 6.1685,
// e_a = 1.50 %, GCI_fine = 2.17 %: compared at the printed precision.
BOOST_AUTO_TEST_CASE(gci_celik_table_1) {
  const auto g = mfv::verify::grid_convergence_index(1 / std::sqrt(18000.0), 1 / std::sqrt(8000.0), 1 / std::sqrt(4500.0), 6.063,
                                                     5.972, 5.863);
  BOOST_TEST(g.converged);
  BOOST_TEST(!g.oscillatory);
  BOOST_TEST(std::fabs(g.r21 - 1.5) < 1e-12);
  BOOST_TEST(std::fabs(g.p - 1.534) <= 0.0005);
  BOOST_TEST(std::fabs(g.phi_ext - 6.1685) <= 0.00005);
  BOOST_TEST(std::fabs(100 * g.e_a - 1.50) <= 0.005);
  BOOST_TEST(std::fabs(100 * g.gci_fine - 2.17) <= 0.005);
}

// Levels at the round-off floor are detected and left out; a reproduced field has no order.
BOOST_AUTO_TEST_CASE(round_off_floor) {
  const auto fit = mfv::verify::fit_orders({0.1, 0.05, 0.025, 0.0125}, {1e-3, 1.25e-4, 1e-15, 1e-15}, {1e-16, 1e-16, 1e-16, 1e-16});
  BOOST_TEST(fit.n_used == 2);
  BOOST_TEST(std::fabs(fit.least_squares - 3) < 1e-9);
  BOOST_TEST(fit.why.find("level(s) 2, 3 at the round-off floor") != std::string::npos);
  const auto exact = study(2, "rsph2", "cubic", 3, "1 + x*y - y^2");
  for (const auto& f : exact.orders.at(mfv::verify::ParticleClass::interior_perturbed)) {
    BOOST_TEST(f.n_used == 0);
    BOOST_TEST(f.within_band);  // exact at every level: nothing to measure, nothing wrong
  }
}

namespace {

/// The errors of levels h = 2^-l with the pairwise orders given.
std::vector<double> errors_with_orders(const std::vector<double>& orders) {
  std::vector<double> e{1};
  for (const double p : orders) e.push_back(e.back() / std::pow(2.0, p));
  return e;
}

mfv::verify::OrderFit judged(const std::vector<double>& orders, double expected = 1) {
  std::vector<double> h;
  for (std::size_t l = 0; l <= orders.size(); ++l) h.push_back(std::ldexp(1.0, -static_cast<int>(l)));
  const auto e = errors_with_orders(orders);
  const std::vector<double> floor(e.size(), 0);
  auto fit = mfv::verify::fit_orders(h, e, floor);
  fit.expected = expected;
  fit.two_sided = true;
  fit.within_band = std::fabs(fit.least_squares - expected) <= 0.3;
  if (!fit.within_band) mfv::verify::refine_verdict(fit, h, e, floor, 0.3, 1000, 3);
  return fit;
}

}  // namespace

// Outside the band: inconclusive while the pairwise orders still move (the 3D rsph2 d_xx study
// at 129^3: 1.85, 1.48, 1.18), judged over the settled levels once they stop, failed where they
// settled outside the band; with two levels the verdict stands.
BOOST_AUTO_TEST_CASE(unsettled_orders_are_inconclusive) {
  const auto moving = judged({1.85, 1.48, 1.18});
  BOOST_TEST(!moving.within_band);
  BOOST_TEST(moving.inconclusive);
  BOOST_TEST(moving.why.find("have not settled (the last two, 1.48 and 1.18") != std::string::npos, moving.why);
  BOOST_TEST(moving.why.find("about 4 more levels") != std::string::npos, moving.why);  // changes -0.37, -0.30: ratio 0.81

  // Levels 1..4 fit 1.39 (outside); the last three settled (1.3, 1.2): their fit, 1.25, decides.
  const auto arrived = judged({2.2, 1.7, 1.3, 1.2});
  BOOST_TEST(arrived.within_band, arrived.why);
  BOOST_TEST(!arrived.inconclusive);
  BOOST_TEST(arrived.first_level == 2);
  BOOST_TEST(std::fabs(arrived.least_squares - 1.25) < 1e-9);

  const auto wrong = judged({1.95, 1.62, 1.6, 1.58});  // settled at 1.6, outside 1 +- 0.3
  BOOST_TEST(!wrong.within_band);
  BOOST_TEST(!wrong.inconclusive);

  const auto away = judged({1.5, 1.2, 1.6, 1.9});  // not settled, and moving away from 1 +- 0.3
  BOOST_TEST(!away.within_band);
  BOOST_TEST(!away.inconclusive, away.why);

  // The uncorrected CSPM of the tutorial: towards the band, but far outside it with growing steps.
  const auto broken = judged({-1.87, -1.58, -0.91});
  BOOST_TEST(!broken.within_band);
  BOOST_TEST(!broken.inconclusive, broken.why);
  BOOST_TEST(broken.why.find("not arriving") != std::string::npos, broken.why);

  const auto three = judged({1.9, 1.5});  // three levels, the finest outside: one change, no rate
  BOOST_TEST(!three.inconclusive);
  BOOST_TEST(three.why.find("no rate to extrapolate") != std::string::npos, three.why);

  const auto two = judged({1.9});  // two levels: nothing to test, the verdict stands
  BOOST_TEST(!two.within_band);
  BOOST_TEST(!two.inconclusive);
}
