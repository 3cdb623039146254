// Kernels: derivatives against an automatic-differentiation twin and finite differences,
// normalisation and moments by quadrature and by fine lattice sums, declared smoothness.
#define BOOST_TEST_MODULE kernels
#include "mfv/oracle/twin.hpp"
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/particles/generators.hpp"

#include <numbers>

namespace {

using mfv::Real;
using mfv::Kernel;
using mfv::Vec;
namespace ut = boost::unit_test;

const std::vector<std::string> kKernels{"cubic", "quintic", "wendland-c2", "wendland-c4"};

template <int Dim>
std::vector<Real> table(const Kernel& k, const Vec<Dim, Real>& rho, int order) {
  std::vector<Real> out(static_cast<std::size_t>(mfv::n_taylor_terms(Dim, order)));
  k.visit([&](auto p) { mfv::kernels::derivative_table<decltype(p), Dim, Real>(rho, order, out); });
  return out;
}

/// Random point with |rho| in (0, support), at least `gap` away from the origin and every knot.
template <int Dim>
Vec<Dim, Real> random_point(mfv::SplitMix64& rng, int support, Real gap) {
  while (true) {
    Vec<Dim, Real> p;
    for (int a = 0; a < Dim; ++a) p[a] = (2 * rng.uniform<Real>() - 1) * support;
    const Real q = p.norm();
    bool ok = q < support - gap && q > gap;
    for (int knot = 1; knot < support; ++knot) ok = ok && std::fabs(q - knot) > gap;
    if (ok) return p;
  }
}

template <int Dim>
void check_against_jets(const std::string& name) {
  const auto k = Kernel::from_name(name);
  mfv::SplitMix64 rng(42 + Dim);
  const auto basis = mfv::taylor_basis<Dim>(3);
  Real worst = 0;
  for (int sample = 0; sample < 200; ++sample) {
    // Include points on the knots and the origin too: the formulas are exact there.
    Vec<Dim, Real> rho = random_point<Dim>(rng, k.support(), 0);
    if (sample == 0) rho.setZero();
    if (sample == 1) rho = Vec<Dim, Real>::Unit(0);
    const auto lib = table<Dim>(k, rho, 3);
    std::array<mfv::oracle::Float50, Dim> r;
    for (int a = 0; a < Dim; ++a) r[a] = rho[a];
    const auto twin = mfv::oracle::twin_kernel_derivatives<Dim>(name, r, 1, 1);
    // Scale per derivative order: the largest magnitude of that order at this point (or 1).
    for (int order = 0; order <= 3; ++order) {
      if (order == 3 && rho.norm() == 0 && k.smoothness() < 3) continue;  // undefined at 0 for C2
      Real scale = 0;
      for (std::size_t t = 0; t < basis.size(); ++t)
        if (mfv::degree<Dim>(basis[t]) == order) scale = std::max(scale, std::fabs(static_cast<Real>(twin[t])));
      scale = std::max(scale, Real(1));
      for (std::size_t t = 0; t < basis.size(); ++t) {
        if (mfv::degree<Dim>(basis[t]) != order) continue;
        const Real err = std::fabs(lib[t] - static_cast<Real>(twin[t])) / scale;
        worst = std::max(worst, err);
        BOOST_TEST_CONTEXT(name << " " << Dim << "D rho = " << rho.transpose() << " t = "
                                << mfv::derivative_name<Dim>(basis[t]))
        BOOST_TEST(err <= 256 * std::numeric_limits<Real>::epsilon());
      }
    }
  }
  BOOST_TEST_MESSAGE(name << " " << Dim << "D: worst relative deviation from the jet twin " << worst);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(derivatives)

// The closed-form radial derivative formulas (value to third derivatives) agree with automatic
// differentiation of W(|r|) in 50 digits. Tolerance: 256 eps(long double) relative to the
// largest derivative of the same order; the formulas take O(10) operations, measured worst
// deviation is printed (about 1e-18).
BOOST_AUTO_TEST_CASE(agree_with_jet_twin) {
  for (const auto& name : kKernels) {
    check_against_jets<1>(name);
    check_against_jets<2>(name);
    check_against_jets<3>(name);
  }
}

// Finite differences of the library's own lower derivatives (long double, 4th-order central
// differences, step 1e-4): gradient vs value, Hessian vs gradient, third vs Hessian, away from
// the knots where the profile is smooth. Truncation ~ step^4 = 1e-16, round-off ~ eps/step =
// 1e-15: tolerance 1e-12 relative to the largest derivative of that order (or 1).
BOOST_AUTO_TEST_CASE(agree_with_finite_differences) {
  const Real step = 1e-4L;
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    mfv::SplitMix64 rng(7);
    auto run = [&]<int Dim>(std::integral_constant<int, Dim>) {
      const auto basis = mfv::taylor_basis<Dim>(3);
      for (int sample = 0; sample < 50; ++sample) {
        const auto rho = random_point<Dim>(rng, k.support(), Real(0.01));
        const auto exact = table<Dim>(k, rho, 3);
        for (std::size_t t = 1; t < basis.size(); ++t) {
          // D^t = D_axis D^(t - e_axis) for the first axis with a non-zero exponent.
          auto lower = basis[t];
          int axis = 0;
          while (lower[axis] == 0) ++axis;
          --lower[axis];
          const int pos = mfv::canonical_position<Dim>(lower);
          const auto eval = [&](Real shift) {
            Vec<Dim, Real> p = rho;
            p[axis] += shift;
            return table<Dim>(k, p, 3)[static_cast<std::size_t>(pos)];
          };
          const Real fd = (eval(-2 * step) - 8 * eval(-step) + 8 * eval(step) - eval(2 * step)) / (12 * step);
          Real scale = 1;
          for (std::size_t s = 0; s < basis.size(); ++s)
            if (mfv::degree<Dim>(basis[s]) == mfv::degree<Dim>(basis[t])) scale = std::max(scale, std::fabs(exact[s]));
          BOOST_TEST_CONTEXT(name << " " << Dim << "D " << mfv::derivative_name<Dim>(basis[t]))
          BOOST_TEST(std::fabs(fd - exact[t]) / scale <= 1e-12L);
        }
      }
    };
    run(std::integral_constant<int, 1>{});
    run(std::integral_constant<int, 2>{});
    run(std::integral_constant<int, 3>{});
  }
}

// Physical derivatives are the table times normalisation / h^(d + |t|).
BOOST_AUTO_TEST_CASE(physical_scaling) {
  const auto k = Kernel::from_name("quintic");
  const Real h = 0.37L;
  const Vec<2, Real> r(0.21L, -0.4L);
  const auto phys = k.derivatives<2, Real>(r, h, 3);
  const auto tab = table<2>(k, Vec<2, Real>(r / h), 3);
  const auto basis = mfv::taylor_basis<2>(3);
  for (std::size_t t = 0; t < basis.size(); ++t) {
    const Real expect = k.normalisation<2, Real>() / std::pow(h, 2 + mfv::degree<2>(basis[t])) * tab[t];
    BOOST_TEST(std::fabs(phys[t] - expect) <= 8 * std::numeric_limits<Real>::epsilon() * std::fabs(expect));
  }
  const Real value = k.value<2, Real>(r, h);
  BOOST_TEST(value == phys[0]);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(normalisation)

namespace {
/// alpha_d S_d int_0^kappa q^(d-1+extra) w(q) dq with 12-point Gauss-Legendre per piece (exact for
/// the polynomial pieces), in long double from the library's profile.
template <int Dim>
Real radial_moment(const Kernel& k, int extra, bool half_line = false) {
  std::vector<mfv::oracle::Float50> xr, wr;
  mfv::oracle::gauss_legendre(12, xr, wr);
  Real total = 0;
  for (int piece = 0; piece < k.support(); ++piece) {
    const Real a = piece, b = piece + 1;
    for (std::size_t g = 0; g < xr.size(); ++g) {
      const Real q = (a + b) / 2 + (b - a) / 2 * static_cast<Real>(xr[g]);
      const Real w = k.visit([&](auto p) { return decltype(p)::template profile<Dim, Real>(q).w; });
      total += static_cast<Real>(wr[g]) * (b - a) / 2 * std::pow(q, Dim - 1 + extra) * w;
    }
  }
  const Real pi = std::numbers::pi_v<Real>;
  const Real sphere = half_line ? 1 : (Dim == 1 ? 2 : Dim == 2 ? 2 * pi : 4 * pi);
  return k.normalisation<Dim, Real>() * sphere * total;
}
}  // namespace

// Every constant in the library integrates to 1 (to 8 eps), and equals the twin's constant
// computed independently from its own profile by 50-digit quadrature (to 8 eps).
BOOST_AUTO_TEST_CASE(constants_by_quadrature) {
  const Real tol = 8 * std::numeric_limits<Real>::epsilon();
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(std::fabs(radial_moment<1>(k, 0) - 1) <= tol);
      BOOST_TEST(std::fabs(radial_moment<2>(k, 0) - 1) <= tol);
      BOOST_TEST(std::fabs(radial_moment<3>(k, 0) - 1) <= tol);
      BOOST_TEST(std::fabs(k.normalisation<1, Real>() / static_cast<Real>(mfv::oracle::twin_normalisation(name, 1)) - 1) <= tol);
      BOOST_TEST(std::fabs(k.normalisation<2, Real>() / static_cast<Real>(mfv::oracle::twin_normalisation(name, 2)) - 1) <= tol);
      BOOST_TEST(std::fabs(k.normalisation<3, Real>() / static_cast<Real>(mfv::oracle::twin_normalisation(name, 3)) - 1) <= tol);
    }
  }
  // The widely copied 3D quintic constant 3/(359 pi) is 0.28 % off: the quadrature sees it.
  const auto q = Kernel::from_name("quintic");
  const Real wrong = 3 / (359 * std::numbers::pi_v<Real>);
  BOOST_TEST(std::fabs(radial_moment<3>(q, 0) * wrong / q.normalisation<3, Real>() - 1) > 1e-3L);
}

// Closed forms (docs/mathematics.md, "Error decomposition") for the cubic spline (h = 1): half-line moments
// int_0^2 q^n W dq = 1/2, 7/30, 1/6, 31/210, 3/20 (n = 0..4) and the per-axis second moment
// int x^2 W dV = 1/3, 31/98, 3/10 in 1, 2, 3 D.
BOOST_AUTO_TEST_CASE(cubic_closed_form_moments) {
  const auto k = Kernel::from_name("cubic");
  const Real half[5] = {1.0L / 2, 7.0L / 30, 1.0L / 6, 31.0L / 210, 3.0L / 20};
  const Real tol = 8 * std::numeric_limits<Real>::epsilon();
  for (int n = 0; n <= 4; ++n) BOOST_TEST(std::fabs(radial_moment<1>(k, n, true) - half[n]) <= tol);
  BOOST_TEST(std::fabs(radial_moment<1>(k, 2) / 1 - 1.0L / 3) <= tol);
  BOOST_TEST(std::fabs(radial_moment<2>(k, 2) / 2 - 31.0L / 98) <= tol);
  BOOST_TEST(std::fabs(radial_moment<3>(k, 2) / 3 - 3.0L / 10) <= tol);
}

// Fine summation: sum_j W(x_j - x0) dx^d over a lattice of spacing dx = h / 16 around an
// arbitrary point. The error of a lattice sum of a compactly supported C^s function decays like
// (dx/h)^(s+2) (Poisson summation); the tolerance is 10 (dx/h)^(s+2), at least 1e-15.
BOOST_AUTO_TEST_CASE(lattice_sums) {
  const Real h = 1, dx = h / 16;
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    const Real tol = std::max(10 * std::pow(dx / h, k.smoothness() + 2), 1e-15L);
    auto run = [&]<int Dim>(std::integral_constant<int, Dim>) {
      const int n = static_cast<int>(2 * k.support() * h / dx) + 3;
      Vec<Dim, Real> x0;
      for (int a = 0; a < Dim; ++a) x0[a] = 0.1234L * (a + 1) * dx;
      std::array<int, Dim> counts;
      counts.fill(n);
      const auto set = mfv::lattice<Dim, Real>(counts, dx, Vec<Dim, Real>::Constant(-(n / 2) * dx));
      Real sum = 0;
      for (const auto& x : set.positions) sum += k.value<Dim, Real>(Vec<Dim, Real>(x - x0), h);
      sum *= std::pow(dx, Dim);
      BOOST_TEST_CONTEXT(name << " " << Dim << "D sum = " << sum)
      BOOST_TEST(std::fabs(sum - 1) <= tol);
    };
    run(std::integral_constant<int, 1>{});
    run(std::integral_constant<int, 2>{});
    run(std::integral_constant<int, 3>{});
  }
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(smoothness)

// The declared smoothness s is right: derivatives of the profile of order <= s are continuous
// at every knot, odd ones up to s vanish at the origin (a radial function is C^s there), and
// order s + 1 jumps somewhere (so the declaration is not an underestimate).
BOOST_AUTO_TEST_CASE(declared_smoothness_matches_profile) {
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    const auto deriv = [&](Real q, int m) {
      const auto d = k.visit([&](auto p) { return decltype(p)::template profile<3, Real>(q); });
      const Real v[4] = {d.w, d.dw, d.d2w, d.d3w};
      return v[m];
    };
    const Real eps = 1e-12L;
    bool jump_above = false;
    for (int knot = 0; knot <= k.support(); ++knot) {
      for (int m = 0; m <= std::min(3, k.smoothness() + 1); ++m) {
        const Real right = deriv(knot + eps, m);
        // At the origin the profile continues as an even function of q.
        const Real left = knot == 0 ? (m % 2 ? -deriv(eps, m) : deriv(eps, m)) : deriv(knot - eps, m);
        const bool continuous = std::fabs(right - left) <= 1e-6L * (1 + std::fabs(right));
        if (m <= k.smoothness()) {
          BOOST_TEST_CONTEXT(name << " knot " << knot << " order " << m) BOOST_TEST(continuous);
        } else if (!continuous) {
          jump_above = true;
        }
      }
    }
    if (k.smoothness() < 3) BOOST_TEST_CONTEXT(name) BOOST_TEST(jump_above);
  }
}

// At the support radius every derivative the library uses is exactly zero, which is why a
// particle there may be left out of the neighbour list without changing any value.
BOOST_AUTO_TEST_CASE(zero_at_support_radius) {
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    const auto at = table<3>(k, Vec<3, Real>(k.support(), 0, 0), 3);
    for (const Real v : at) BOOST_TEST(v == 0);
    // Just inside, the derivatives up to the smoothness order are tiny.
    const auto inside = table<1>(k, Vec<1, Real>(k.support() - 1e-6L), std::min(3, k.smoothness()));
    for (const Real v : inside) BOOST_TEST(std::fabs(v) < 1e-5L);
  }
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_CASE(names) {
  BOOST_TEST(Kernel::names().size() == 4u);
  for (const auto& n : Kernel::names()) BOOST_TEST(Kernel::from_name(n).name() == n);
  BOOST_CHECK_EXCEPTION(Kernel::from_name("gaussian"), mfv::InputError, [](const mfv::InputError& e) {
    return std::string(e.what()).find("unknown kernel 'gaussian' (known: cubic, quintic, wendland-c2, wendland-c4)") !=
           std::string::npos;
  });
}
