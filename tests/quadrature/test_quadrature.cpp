// Continuous kernel integrals (GSL): kernel constants and moments against closed forms, the
// continuous schemes' polynomial reproduction at interior, boundary and interface points in 1-3 D,
// the truncated first moment at a free boundary, error reporting.
#define BOOST_TEST_MODULE quadrature
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/quadrature/continuous.hpp"
#include "mfv/oracle/twin.hpp"

#include <numbers>

namespace {
namespace q = mfv::quadrature;
using mfv::Kernel;

template <int Dim>
q::Field<Dim> field_of(const mfv::PiecewisePolynomial<Dim, double>& p) {
  return {[p](const mfv::Vec<Dim, double>& y, int side) { return p.derivative(mfv::MultiIndex<Dim>{}, y, side); },
          [p](const mfv::Vec<Dim, double>& y, int side) {
            mfv::Vec<Dim, double> g;
            for (int a = 0; a < Dim; ++a) {
              mfv::MultiIndex<Dim> e{};
              e[static_cast<std::size_t>(a)] = 1;
              g[a] = p.derivative(e, y, side);
            }
            return g;
          }};
}

template <int Dim>
q::Domain<Dim> box(double lo, double hi) {
  return {mfv::Vec<Dim, double>::Constant(lo), mfv::Vec<Dim, double>::Constant(hi), nullptr};
}
}  // namespace

// Normalisation: the integral of W over a ball far from any boundary is 1, for every kernel in
// 1, 2, 3 D, to 1e-13 relative or better, from the library's constants; and the second moment
// per axis equals the exact value (50-digit Gauss-Legendre of the twin's own profile, exact for
// the polynomial pieces). The cubic's per-axis second moments are 1/3, 31/98, 3/10 (closed form).
BOOST_AUTO_TEST_CASE(kernel_constants_and_moments) {
  const q::Tolerance tol{1e-13, 1e-14};
  for (const auto& name : Kernel::names()) {
    const auto k = Kernel::from_name(name);
    auto run = [&]<int Dim>(std::integral_constant<int, Dim>) {
      const auto m = q::kernel_moments<Dim>(k, 1.0, box<Dim>(-10, 10), mfv::Vec<Dim, double>::Zero(), 2, tol);
      BOOST_TEST_CONTEXT(name << " " << Dim << "D") {
        BOOST_TEST(m.report.ok());
        BOOST_TEST(std::fabs(m.value[0] - 1) < 1e-13);
        // Per-axis second moment (x^2 is at canonical position 1 + Dim).
        const auto twin = mfv::oracle::twin_normalisation(name, Dim);
        mfv::oracle::Float50 second = 0;
        const auto knots = mfv::oracle::twin_knots(name);
        for (std::size_t p = 0; p + 1 < knots.size(); ++p)
          second += mfv::oracle::integrate([&](const mfv::oracle::Float50& qq) {
            mfv::oracle::Float50 v = mfv::oracle::twin_profile<mfv::oracle::Float50>(name, Dim, qq, qq);
            for (int e = 0; e < Dim + 1; ++e) v *= qq;
            return v;
          }, knots[p], knots[p + 1]);
        const double pi = std::numbers::pi;
        const double sphere = Dim == 1 ? 2 : Dim == 2 ? 2 * pi : 4 * pi;
        const double exact = static_cast<double>(twin * second) * sphere / Dim;
        BOOST_TEST(std::fabs(m.value[1 + Dim] / exact - 1) < 1e-13);
        if (name == "cubic") {
          const double closed[3] = {1.0 / 3, 31.0 / 98, 3.0 / 10};
          BOOST_TEST(std::fabs(m.value[1 + Dim] / closed[Dim - 1] - 1) < 1e-13);
        }
      }
    };
    run(std::integral_constant<int, 1>{});
    run(std::integral_constant<int, 2>{});
    run(std::integral_constant<int, 3>{});
  }
}

// The cubic's 1D half-line moments int_0^2 q^n W = 1/2, 7/30, 1/6, 31/210, 3/20 (n = 0..4), by
// GSL on the library's profile; and a constant off by 0.3 % (the 3D quintic's 3/(359 pi)) is
// caught by the same check.
BOOST_AUTO_TEST_CASE(half_line_moments_and_a_wrong_constant) {
  const auto cubic = [](double x) { return mfv::kernels::CubicSpline::profile<1, double>(x).w; };
  const double expect[5] = {1.0 / 2, 7.0 / 30, 1.0 / 6, 31.0 / 210, 3.0 / 20};
  for (int n = 0; n <= 4; ++n) {
    const auto r = q::integrate_1d([&](double x) { return std::pow(x, n) * cubic(x); }, {0, 1, 2}, {1e-13, 1e-14});
    BOOST_TEST(r.status == 0);
    BOOST_TEST(std::fabs(r.value / expect[n] - 1) < 1e-13);
  }
  const auto quintic = [](double x) { return mfv::kernels::QuinticSpline::profile<3, double>(x).w; };
  const auto radial = q::integrate_1d([&](double x) { return x * x * quintic(x); }, {0, 1, 2, 3}, {1e-13, 1e-14});
  const double right = 4 * std::numbers::pi * mfv::kernels::QuinticSpline::normalisation<3, double>() * radial.value;
  const double wrong = 4 * std::numbers::pi * (3 / (359 * std::numbers::pi)) * radial.value;
  BOOST_TEST(std::fabs(right - 1) < 1e-13);
  BOOST_TEST(std::fabs(wrong - 1) > 1e-3);  // 0.28 % off: far outside the 1e-13 check
}

// A free boundary in 1D: at the boundary point itself the truncated moments of the cubic are
// M0 = 1/2 and M1 = 7h/30, so the continuous Shepard value of f = 3 + 2x is f(x) + 2 (7h/15):
// the amount the truncated first moment predicts. The quadrature reproduces it to 1e-13.
BOOST_AUTO_TEST_CASE(shepard_at_a_free_boundary) {
  const auto k = Kernel::from_name("cubic");
  const double h = 0.3;
  const auto f = field_of<1>(mfv::PiecewisePolynomial<1, double>(mfv::Polynomial<1, double>::parse("3 + 2*x")));
  const auto r = q::continuous_evaluate<1>("shepard", k, h, box<1>(0, 5), mfv::Vec<1, double>(0), f, {1e-13, 1e-14});
  BOOST_TEST(r.report.ok());
  BOOST_TEST(std::fabs(r.values[0] - (3 + 2 * 7 * h / 15)) < 1e-13);
  // In 2D at a point at distance 0.1 from one edge: Shepard - f = g . M1 / M0 for linear f.
  const auto f2 = field_of<2>(mfv::PiecewisePolynomial<2, double>(mfv::Polynomial<2, double>::parse("1 + x - 2*y")));
  const q::Domain<2> d{mfv::Vec<2, double>(0, -5), mfv::Vec<2, double>(5, 5), nullptr};
  const mfv::Vec<2, double> x(0.1, 0.2);
  const auto s = q::continuous_evaluate<2>("shepard", k, h, d, x, f2, {1e-12, 1e-14});
  const auto m = q::kernel_moments<2>(k, h, d, x, 1, {1e-13, 1e-14});
  const double predicted = (m.value[1] * 1 + m.value[2] * -2) / m.value[0];
  BOOST_TEST(std::fabs((s.values[0] - (1 + 0.1 - 0.4)) - predicted) < 1e-12);
  BOOST_TEST(std::fabs(predicted) > 1e-2);  // a real, not a vanishing, boundary effect
}

// rsph-k and rdsph-k in continuous form reproduce polynomials of degree k (rdsph-k: a different
// one on each side) to the quadrature tolerance, at interior, boundary and interface points:
// every output is within its error estimate (propagated from the integrals' GSL error estimates
// through the solve), the estimate stays below 1e-8 on h^|a| D^a f (GSL's estimates are
// conservative), and the actual error below max_scaled_error (measured: 1e-14 in 1D and 2D,
// 2e-13 in 3D, printed).
template <int Dim>
void reproduce(const std::string& kernel_name, int k, const std::vector<mfv::Vec<Dim, double>>& points, double max_scaled_error,
               q::Tolerance tol = {1e-11, 1e-13}, bool clean_report = true) {
  const auto kernel = Kernel::from_name(kernel_name);
  const double h = 0.1;
  const auto iface = mfv::geometry::make_halfspace<Dim>(mfv::Vec<Dim, mfv::Real>::Unit(0), 0.5L);
  const q::Domain<Dim> d{mfv::Vec<Dim, double>::Zero(), mfv::Vec<Dim, double>::Ones(), iface.get()};
  std::string left = "1", right = "2";
  const char* axes[3] = {"x", "y", "z"};
  for (int p = 1; p <= k; ++p)
    for (int a = 0; a < Dim; ++a) {
      left += " + " + std::to_string(p + a) + "*" + axes[a] + "^" + std::to_string(p);
      right += " - " + std::to_string(a + 1) + "*" + axes[a] + "^" + std::to_string(p);
    }
  if (Dim > 1 && k >= 2) left += " + 3*x*y", right += " - x*y";
  const auto poly = mfv::PiecewisePolynomial<Dim, double>()
                        .on_side(0, mfv::Polynomial<Dim, double>::parse(left))
                        .on_side(1, mfv::Polynomial<Dim, double>::parse(right));
  const auto f = field_of<Dim>(poly);
  double worst_actual = 0, worst_estimate = 0;
  for (const std::string family : {"rsph", "rdsph"}) {
    for (const auto& x : points) {
      const bool interface = std::fabs(x[0] - 0.5) < 2 * h * kernel.support() / 2;
      if (family == "rsph" && interface) continue;  // one polynomial across sides only
      const auto r = q::continuous_evaluate<Dim>(family + std::to_string(k), kernel, h, d, x, f, tol);
      BOOST_TEST_CONTEXT(family << k << " " << kernel_name << " " << Dim << "D at " << x.transpose() << ": " << r.report.message) {
        if (clean_report) BOOST_TEST(r.report.ok());
        BOOST_TEST(!r.singular);
        for (std::size_t c = 0; c < r.outputs.size(); ++c) {
          const double exact = poly.exact(r.outputs[c], x, d.side(x));
          const double scale = std::pow(h, r.outputs[c].order());
          worst_actual = std::max(worst_actual, std::fabs(r.values[c] - exact) * scale);
          worst_estimate = std::max(worst_estimate, r.errors[c] * scale);
          BOOST_TEST_CONTEXT(r.outputs[c].name << ": " << r.values[c] << " vs " << exact << ", estimated error " << r.errors[c]) {
            BOOST_TEST(std::fabs(r.values[c] - exact) <= r.errors[c] + 1e-13 * (1 + std::fabs(exact)));
            if (clean_report) BOOST_TEST(r.errors[c] * scale <= 1e-8);
            BOOST_TEST(std::fabs(r.values[c] - exact) * scale <= max_scaled_error);
          }
        }
      }
    }
  }
  BOOST_TEST_MESSAGE(kernel_name << " k = " << k << " " << Dim << "D: worst |error| h^|a| = " << worst_actual
                                 << ", worst estimate " << worst_estimate);
}

BOOST_AUTO_TEST_CASE(continuous_reproduction_1d) {
  // interior, at the free boundary, at the interface (on it and next to it)
  const std::vector<mfv::Vec<1, double>> pts{mfv::Vec<1, double>(0.25), mfv::Vec<1, double>(0.0), mfv::Vec<1, double>(0.03),
                                             mfv::Vec<1, double>(0.5), mfv::Vec<1, double>(0.47), mfv::Vec<1, double>(0.56)};
  reproduce<1>("cubic", 1, pts, 1e-12);
  reproduce<1>("cubic", 2, pts, 1e-12);
  reproduce<1>("quintic", 3, pts, 1e-12);
}

BOOST_AUTO_TEST_CASE(continuous_reproduction_2d) {
  const std::vector<mfv::Vec<2, double>> pts{mfv::Vec<2, double>(0.25, 0.5), mfv::Vec<2, double>(0.05, 0.5), mfv::Vec<2, double>(0.02, 0.03),
                                             mfv::Vec<2, double>(0.5, 0.5), mfv::Vec<2, double>(0.45, 0.97)};
  reproduce<2>("cubic", 1, pts, 1e-12);
  reproduce<2>("wendland-c4", 2, pts, 1e-12);
}

BOOST_AUTO_TEST_CASE(continuous_reproduction_3d) {
  const std::vector<mfv::Vec<3, double>> pts{mfv::Vec<3, double>(0.25, 0.5, 0.5), mfv::Vec<3, double>(0.02, 0.5, 0.5),
                                             mfv::Vec<3, double>(0.5, 0.5, 0.5)};
  reproduce<3>("cubic", 1, pts, 1e-11);
}

BOOST_AUTO_TEST_CASE(continuous_reproduction_3d_second_order, *boost::unit_test::label("full")) {
  // At a box edge (two faces within reach) and at the interface, 1e-9 requested. At the edge GSL
  // reports rounding in some azimuthal integrals and its error estimates are pessimistic
  // (1e-7 where the actual error is 6e-11, measured): the result must still be within its
  // estimate and the report must say so, which is what this checks.
  const std::vector<mfv::Vec<3, double>> pts{mfv::Vec<3, double>(0.02, 0.5, 0.03), mfv::Vec<3, double>(0.5, 0.4, 0.5)};
  reproduce<3>("cubic", 2, pts, 1e-9, {1e-9, 1e-11}, false);
}

// The pair forms' continuous forms on a quadratic: with the whole support inside the box,
// Brookshaw's, sph's and Fatehi & Manzari's Laplacians and the conservative gradient (the
// smoothed gradient of a quadratic) are exact to the quadrature; Morris's eta shifts its
// Laplacian by a few per cent (2.8 % in 1D, 2.1 % in 2D for this kernel, measured). At the free
// boundary only Fatehi & Manzari's stays exact, Brookshaw's misses by order 1 / h (the missing
// half of the support).
template <int Dim>
void pair_forms(const mfv::Vec<Dim, double>& inside, const mfv::Vec<Dim, double>& edge) {
  const auto kernel = Kernel::from_name("wendland-c4");
  const double h = 0.1;
  const q::Domain<Dim> d{mfv::Vec<Dim, double>::Zero(), mfv::Vec<Dim, double>::Ones(), nullptr};
  const std::string text = Dim == 1 ? "1 + 2*x - 3*x^2" : Dim == 2 ? "1 + 2*x - 3*x^2 + 5*x*y + 2*y^2" : "1 + x*y - 3*x^2 + 2*z^2 - y*z";
  const auto poly = mfv::PiecewisePolynomial<Dim, double>(mfv::Polynomial<Dim, double>::parse(text));
  const auto f = field_of<Dim>(poly);
  const q::Tolerance tol{1e-11, 1e-13};
  const auto lap = poly.exact(mfv::laplacian_output<Dim>(), inside, 0);
  for (const std::string scheme : {"brookshaw", "sph-laplacian", "fatehi-manzari", "sph-sym"}) {
    const auto r = q::continuous_evaluate<Dim>(scheme, kernel, h, d, inside, f, tol);
    for (std::size_t c = 0; c < r.outputs.size(); ++c) {
      const double exact = poly.exact(r.outputs[c], inside, 0);
      BOOST_TEST_CONTEXT(scheme << " " << Dim << "D " << r.outputs[c].name << ": " << r.values[c] << " vs " << exact << ", error "
                                << r.errors[c] << ", " << r.report.message) {
        BOOST_TEST(r.report.ok());
        BOOST_TEST(std::fabs(r.values[c] - exact) <= r.errors[c] + 1e-12 * (1 + std::fabs(exact)));
        BOOST_TEST(r.errors[c] * h * h <= 1e-8);
      }
    }
  }
  const auto morris = q::continuous_evaluate<Dim>("morris", kernel, h, d, inside, f, tol);
  BOOST_TEST_CONTEXT("morris " << Dim << "D: " << morris.values[0] << " vs " << lap) {
    BOOST_TEST(std::fabs(morris.values[0] - lap) > 1e-2 * std::fabs(lap));
    BOOST_TEST(std::fabs(morris.values[0] - lap) < 5e-2 * std::fabs(lap));
  }
  const auto fm = q::continuous_evaluate<Dim>("fatehi-manzari", kernel, h, d, edge, f, tol);
  const auto brookshaw = q::continuous_evaluate<Dim>("brookshaw", kernel, h, d, edge, f, tol);
  const auto lap_edge = poly.exact(mfv::laplacian_output<Dim>(), edge, 0);
  BOOST_TEST_CONTEXT(Dim << "D at the edge: fatehi-manzari " << fm.values[0] << ", brookshaw " << brookshaw.values[0] << " vs " << lap_edge) {
    BOOST_TEST(std::fabs(fm.values[0] - lap_edge) <= fm.errors[0] + 1e-10 * (1 + std::fabs(lap_edge)));
    BOOST_TEST(std::fabs(brookshaw.values[0] - lap_edge) > 1.0);
  }
}

BOOST_AUTO_TEST_CASE(pair_forms_continuous) {
  pair_forms<1>(mfv::Vec<1, double>(0.5), mfv::Vec<1, double>(0.02));
  pair_forms<2>(mfv::Vec<2, double>(0.5, 0.45), mfv::Vec<2, double>(0.02, 0.5));
}

BOOST_AUTO_TEST_CASE(pair_forms_continuous_3d, *boost::unit_test::label("full")) {
  pair_forms<3>(mfv::Vec<3, double>(0.5, 0.45, 0.5), mfv::Vec<3, double>(0.02, 0.5, 0.5));
}

// Requests the quadrature cannot meet are reported, not hidden; bad requests are errors.
BOOST_AUTO_TEST_CASE(reports_and_refusals) {
  const auto k = Kernel::from_name("cubic");
  const auto f = field_of<2>(mfv::PiecewisePolynomial<2, double>(mfv::Polynomial<2, double>::parse("x")));
  const auto impossible = q::continuous_evaluate<2>("cspm", k, 0.1, box<2>(0, 1), mfv::Vec<2, double>(0.3, 0.3), f, {1e-30, 0});
  BOOST_TEST(!impossible.report.ok());
  BOOST_TEST(!impossible.report.message.empty());
  BOOST_CHECK_THROW(q::continuous_evaluate<2>("cspm", k, 0.1, box<2>(0, 1), mfv::Vec<2, double>(2, 0.3), f, {}), mfv::InputError);
  BOOST_CHECK_THROW(q::continuous_evaluate<2>("rsph3", k, 0.1, box<2>(0, 1), mfv::Vec<2, double>(0.3, 0.3), f, {}), mfv::UnsupportedError);
  BOOST_CHECK_THROW(q::continuous_evaluate<2>("magic", k, 0.1, box<2>(0, 1), mfv::Vec<2, double>(0.3, 0.3), f, {}), mfv::InputError);
}
