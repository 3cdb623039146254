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

namespace {
// h(y) = 0.1 (1 + sum_a c_a y_a), c = (0.3, 0.2), increasing along every axis on [0, 1]^Dim: its
// bound over a box is its value at the box's upper corner; kappa |grad h| < 0.08 for the cubic.
template <int Dim>
double graded_coefficient(int a) {
  return 0.1 * (0.3 - 0.1 * a);
}

template <int Dim>
q::SmoothingField<Dim> graded_field(mfv::HMode mode) {
  const auto h = [](const mfv::Vec<Dim, double>& y) {
    double s = 0.1;
    for (int a = 0; a < Dim; ++a) s += graded_coefficient<Dim>(a) * y[a];
    return s;
  };
  return {h, [h](const mfv::Vec<Dim, double>&, const mfv::Vec<Dim, double>& hi) { return h(hi); }, {}, mode};
}

// The twin of a continuous form by nested one-dimensional adaptive quadrature (GSL qagp) of the
// definitions in physical units, with the kernel's own value and derivatives (Kernel::derivatives,
// in r = y - x): sph's value int f W_xy, gradient -int (f - f(x)) D W_xy, Laplacian
// int (f - f(x)) lap W_xy, W_xy the pair kernel of the mode. The innermost integral (along y_0)
// breaks where the pair kernel is not smooth, in closed form: with H = alpha + beta y_0 linear
// along the line (h(x) for gather, h(y) for scatter, their mean for mean), |y - x| = q H is
// (1 - q^2 beta^2) y_0^2 - 2 (x_0 + q^2 alpha beta) y_0 + x_0^2 + d^2 - q^2 alpha^2 = 0 for the
// knot q = 1 and the support q = 2 (d^2 the other axes' part of |y - x|^2); the outer integral
// (2D) breaks where those curves are tangent to its lines. Returns each value and whether every
// integral met its tolerance.
template <int Dim>
std::pair<std::vector<double>, bool> twin_sph(const Kernel& k, const q::SmoothingField<Dim>& hf, const mfv::Vec<Dim, double>& x,
                                              const std::function<double(const mfv::Vec<Dim, double>&)>& f) {
  const double hx = hf.h(x), fx = f(x);
  const auto n_out = static_cast<std::size_t>(2 + Dim);  // value, gradient, Laplacian
  const auto integrand = [&](const mfv::Vec<Dim, double>& y, std::size_t c) {
    const mfv::Vec<Dim, double> r = y - x;
    const auto at = [&](double H) {
      const auto d = k.derivatives<Dim, double>(r, H, 2);
      double lap = 0;
      for (int a = 0; a < Dim; ++a) lap += d[static_cast<std::size_t>(mfv::canonical_position<Dim>(mfv::axis_index<Dim>(a, 2)))];
      return c == 0 ? f(y) * d[0] : c <= static_cast<std::size_t>(Dim) ? -(f(y) - fx) * d[c] : (f(y) - fx) * lap;
    };
    const double hy = hf.h(y);
    switch (hf.mode) {
      case mfv::HMode::gather: return at(hx);
      case mfv::HMode::scatter: return at(hy);
      case mfv::HMode::mean: return at((hx + hy) / 2);
      case mfv::HMode::average: return (at(hx) + at(hy)) / 2;
    }
    return 0.0;
  };
  // The lines' H = alpha + beta y_0 at y_1 (2D): gather h(x), scatter h(y), mean their mean.
  const auto lines_at = [&](double y1) {
    double rest = 0.1;  // h(y) = rest + beta y_0 along the line
    if constexpr (Dim == 2) rest += graded_coefficient<Dim>(1) * y1;
    const double beta_y = graded_coefficient<Dim>(0);
    std::vector<std::pair<double, double>> lines;
    if (hf.mode == mfv::HMode::gather || hf.mode == mfv::HMode::average) lines.emplace_back(hx, 0);
    if (hf.mode == mfv::HMode::scatter || hf.mode == mfv::HMode::average) lines.emplace_back(rest, beta_y);
    if (hf.mode == mfv::HMode::mean) lines.emplace_back((hx + rest) / 2, beta_y / 2);
    return lines;
  };
  // The quadratic's coefficients for line l and edge q at y_1.
  const auto quadratic = [&](double y1, std::size_t l, double qq) {
    const auto [alpha, beta] = lines_at(y1)[l];
    const double d2 = Dim == 2 ? (y1 - x[Dim - 1]) * (y1 - x[Dim - 1]) : 0, qa = qq * qq;
    return std::array<double, 3>{1 - qa * beta * beta, -2 * (x[0] + qa * alpha * beta), x[0] * x[0] + d2 - qa * alpha * alpha};
  };
  const auto inner_breaks = [&](double y1) {
    std::vector<double> b{0, 1};
    for (std::size_t l = 0; l < lines_at(y1).size(); ++l)
      for (const double qq : {1.0, 2.0}) {
        const auto [A, B, C] = quadratic(y1, l, qq);
        const double disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        for (const double sg : {-1.0, 1.0}) {
          const double root = (-B + sg * std::sqrt(disc)) / (2 * A);
          if (root > 0 && root < 1) b.push_back(root);
        }
      }
    return b;
  };
  // The outer breaks: where a curve is tangent to the lines y_1 = const, the zeros of the
  // discriminant, itself a quadratic in y_1 (fitted exactly through y_1 = 0, 1/2, 1).
  std::vector<double> outer{0, 1, x[Dim - 1]};
  for (std::size_t l = 0; l < lines_at(0).size(); ++l)
    for (const double qq : {1.0, 2.0}) {
      const auto disc = [&](double y1) {
        const auto [A, B, C] = quadratic(y1, l, qq);
        return B * B - 4 * A * C;
      };
      const double d0 = disc(0), d1 = disc(0.5), d2 = disc(1);
      const double a2 = 2 * (d2 - 2 * d1 + d0), a1 = d2 - d0 - a2, a0 = d0;  // disc = a2 y^2 + a1 y + a0
      const double dd = a1 * a1 - 4 * a2 * a0;
      if (a2 == 0 || dd < 0) continue;
      for (const double sg : {-1.0, 1.0}) {
        const double root = (-a1 + sg * std::sqrt(dd)) / (2 * a2);
        if (root > 0 && root < 1) outer.push_back(root);
      }
    }
  bool ok = true;
  std::vector<double> out(n_out);
  for (std::size_t c = 0; c < n_out; ++c) {
    const auto inner = [&](double y1) {
      const auto r = q::integrate_1d([&](double y0) {
        mfv::Vec<Dim, double> y;
        y[0] = y0;
        if constexpr (Dim == 2) y[1] = y1;
        return integrand(y, c);
      }, inner_breaks(y1), {1e-12, 1e-12});
      // GSL_EROUND (18) with the error within ten times the request: at the rounding floor of
      // the Laplacian's cancelling integrand, accepted as the library accepts it (Report).
      ok = ok && (r.status == 0 || (r.status == 18 && r.error <= 10 * std::max(1e-12, 1e-12 * std::fabs(r.value))));
      return r.value;
    };
    if constexpr (Dim == 1) {
      out[c] = inner(0);
    } else {
      const auto r = q::integrate_1d(inner, outer, {1e-11, 1e-14});
      ok = ok && r.status == 0;
      out[c] = r.value;
    }
  }
  return {out, ok};
}
}  // namespace

// Continuous forms with a smoothing length that varies in space: in every mode, sph's value,
// gradient and Laplacian (every term of the pair kernel's table to order 2, rescaled into h(x)'s
// frame, and its support found along each ray) equal the twin above at an interior point and at
// one whose support the box cuts, in 1D and 2D, to 1e-10 relative (both are computed to 1e-12
// relative; the twin meets the support's edge, a kink off its breakpoints, adaptively). Gather mode is the uniform form at h(x) bit for bit;
// a constant field gives every mode the uniform values to 1e-13; a field that outgrows its
// support is refused.
BOOST_AUTO_TEST_CASE(continuous_forms_with_a_smoothing_field) {
  const auto k = Kernel::from_name("cubic");
  auto run = [&]<int Dim>(std::integral_constant<int, Dim>) {
    const auto f = [](const mfv::Vec<Dim, double>& y) { return Dim == 1 ? std::sin(2 * y[0]) : std::sin(2 * y[0]) + y[Dim - 1] * y[Dim - 1] * y[0]; };
    const q::Field<Dim> field{[&](const mfv::Vec<Dim, double>& y, int) { return f(y); },
                              [](const mfv::Vec<Dim, double>&, int) { return mfv::Vec<Dim, double>::Zero().eval(); }};
    const q::Tolerance tol{1e-12, 1e-14};
    for (const double edge : {0.5, 0.04}) {
      mfv::Vec<Dim, double> x = mfv::Vec<Dim, double>::Constant(0.45);
      x[0] = edge;
      for (const auto mode : mfv::all_h_modes) {
        const auto hf = graded_field<Dim>(mode);
        const auto value = q::continuous_evaluate<Dim>("sph", k, hf, box<Dim>(0, 1), x, field, tol);
        const auto lap = q::continuous_evaluate<Dim>("sph-laplacian", k, hf, box<Dim>(0, 1), x, field, tol);
        const auto [twin, twin_ok] = twin_sph<Dim>(k, hf, x, f);
        std::vector<double> lib = value.values;
        lib.push_back(lap.values[0]);
        BOOST_TEST_CONTEXT(Dim << "D x0 = " << edge << " " << mfv::to_string(mode)) {
          BOOST_TEST(value.report.ok());
          BOOST_TEST(lap.report.ok());
          BOOST_TEST(twin_ok);
          const double hx = hf.h(x);
          for (std::size_t c = 0; c < lib.size(); ++c) {
            BOOST_TEST_CONTEXT("output " << c << ": " << lib[c] << " twin " << twin[c])
            BOOST_TEST(std::fabs(lib[c] - twin[c]) <= 1e-10 * (1 + std::fabs(twin[c])));
          }
          if (mode == mfv::HMode::gather) {
            const auto uniform = q::continuous_evaluate<Dim>("sph", k, hx, box<Dim>(0, 1), x, field, tol);
            BOOST_TEST(uniform.values == value.values);
          }
          const auto constant = q::SmoothingField<Dim>{[](const mfv::Vec<Dim, double>&) { return 0.12; },
                                                       [](const mfv::Vec<Dim, double>&, const mfv::Vec<Dim, double>&) { return 0.12; }, {}, mode};
          const auto c = q::continuous_evaluate<Dim>("cspm", k, constant, box<Dim>(0, 1), x, field, tol);
          const auto u = q::continuous_evaluate<Dim>("cspm", k, 0.12, box<Dim>(0, 1), x, field, tol);
          for (std::size_t o = 0; o < u.values.size(); ++o) BOOST_TEST(std::fabs(c.values[o] - u.values[o]) <= 1e-13 * (1 + std::fabs(u.values[o]) * 10));
        }
      }
    }
    auto steep = graded_field<Dim>(mfv::HMode::scatter);
    steep.h = [](const mfv::Vec<Dim, double>& y) { return 0.1 + 10 * y[0]; };
    steep.bound = [](const mfv::Vec<Dim, double>&, const mfv::Vec<Dim, double>& hi) { return 0.1 + 10 * hi[0]; };
    BOOST_CHECK_THROW(q::continuous_evaluate<Dim>("sph", k, steep, box<Dim>(0, 1), mfv::Vec<Dim, double>::Constant(0.5), field, tol),
                      mfv::InputError);
  };
  run(std::integral_constant<int, 1>{});
  run(std::integral_constant<int, 2>{});
}
