// Kernels: derivatives against an automatic-differentiation twin and finite differences,
// normalisation and moments by quadrature and by fine lattice sums, declared smoothness.
#define BOOST_TEST_MODULE kernels
#include "mfv/verify/twin.hpp"
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/particles/generators.hpp"

#include <numbers>

namespace {

using LD = long double;
using mfv::Kernel;
using mfv::Vec;
namespace ut = boost::unit_test;

const std::vector<std::string> kKernels{"cubic", "quintic", "wendland-c2", "wendland-c4"};

template <int Dim>
std::vector<LD> table(const Kernel& k, const Vec<Dim, LD>& rho, int order) {
  std::vector<LD> out(static_cast<std::size_t>(mfv::n_taylor_terms(Dim, order)));
  k.visit([&](auto p) { mfv::kernels::derivative_table<decltype(p), Dim, LD>(rho, order, out); });
  return out;
}

/// Random point with |rho| in (0, support), at least `gap` away from the origin and every knot.
template <int Dim>
Vec<Dim, LD> random_point(mfv::SplitMix64& rng, int support, LD gap) {
  while (true) {
    Vec<Dim, LD> p;
    for (int a = 0; a < Dim; ++a) p[a] = (2 * rng.uniform<LD>() - 1) * support;
    const LD q = p.norm();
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
  LD worst = 0;
  for (int sample = 0; sample < 200; ++sample) {
    // Include points on the knots and the origin too: the formulas are exact there.
    Vec<Dim, LD> rho = random_point<Dim>(rng, k.support(), 0);
    if (sample == 0) rho.setZero();
    if (sample == 1) rho = Vec<Dim, LD>::Unit(0);
    const auto lib = table<Dim>(k, rho, 3);
    std::array<mfv::oracle::Real, Dim> r;
    for (int a = 0; a < Dim; ++a) r[a] = rho[a];
    const auto twin = mfv::oracle::twin_kernel_derivatives<Dim>(name, r, 1, 1);
    // Scale per derivative order: the largest magnitude of that order at this point (or 1).
    for (int order = 0; order <= 3; ++order) {
      if (order == 3 && rho.norm() == 0 && k.smoothness() < 3) continue;  // undefined at 0 for C2
      LD scale = 0;
      for (std::size_t t = 0; t < basis.size(); ++t)
        if (mfv::degree<Dim>(basis[t]) == order) scale = std::max(scale, std::fabs(static_cast<LD>(twin[t])));
      scale = std::max(scale, LD(1));
      for (std::size_t t = 0; t < basis.size(); ++t) {
        if (mfv::degree<Dim>(basis[t]) != order) continue;
        const LD err = std::fabs(lib[t] - static_cast<LD>(twin[t])) / scale;
        worst = std::max(worst, err);
        BOOST_TEST_CONTEXT(name << " " << Dim << "D rho = " << rho.transpose() << " t = "
                                << mfv::derivative_name<Dim>(basis[t]))
        BOOST_TEST(err <= 256 * std::numeric_limits<LD>::epsilon());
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
  const LD step = 1e-4L;
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    mfv::SplitMix64 rng(7);
    auto run = [&]<int Dim>(std::integral_constant<int, Dim>) {
      const auto basis = mfv::taylor_basis<Dim>(3);
      for (int sample = 0; sample < 50; ++sample) {
        const auto rho = random_point<Dim>(rng, k.support(), LD(0.01));
        const auto exact = table<Dim>(k, rho, 3);
        for (std::size_t t = 1; t < basis.size(); ++t) {
          // D^t = D_axis D^(t - e_axis) for the first axis with a non-zero exponent.
          auto lower = basis[t];
          int axis = 0;
          while (lower[axis] == 0) ++axis;
          --lower[axis];
          const int pos = mfv::canonical_position<Dim>(lower);
          const auto eval = [&](LD shift) {
            Vec<Dim, LD> p = rho;
            p[axis] += shift;
            return table<Dim>(k, p, 3)[static_cast<std::size_t>(pos)];
          };
          const LD fd = (eval(-2 * step) - 8 * eval(-step) + 8 * eval(step) - eval(2 * step)) / (12 * step);
          LD scale = 1;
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
  const LD h = 0.37L;
  const Vec<2, LD> r(0.21L, -0.4L);
  const auto phys = k.derivatives<2, LD>(r, h, 3);
  const auto tab = table<2>(k, Vec<2, LD>(r / h), 3);
  const auto basis = mfv::taylor_basis<2>(3);
  for (std::size_t t = 0; t < basis.size(); ++t) {
    const LD expect = k.normalisation<2, LD>() / std::pow(h, 2 + mfv::degree<2>(basis[t])) * tab[t];
    BOOST_TEST(std::fabs(phys[t] - expect) <= 8 * std::numeric_limits<LD>::epsilon() * std::fabs(expect));
  }
  const LD value = k.value<2, LD>(r, h);
  BOOST_TEST(value == phys[0]);
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(normalisation)

namespace {
/// alpha_d S_d int_0^kappa q^(d-1+extra) w(q) dq with 12-point Gauss-Legendre per piece (exact for
/// the polynomial pieces), in long double from the library's profile.
template <int Dim>
LD radial_moment(const Kernel& k, int extra, bool half_line = false) {
  std::vector<mfv::oracle::Real> xr, wr;
  mfv::oracle::gauss_legendre(12, xr, wr);
  LD total = 0;
  for (int piece = 0; piece < k.support(); ++piece) {
    const LD a = piece, b = piece + 1;
    for (std::size_t g = 0; g < xr.size(); ++g) {
      const LD q = (a + b) / 2 + (b - a) / 2 * static_cast<LD>(xr[g]);
      const LD w = k.visit([&](auto p) { return decltype(p)::template profile<Dim, LD>(q).w; });
      total += static_cast<LD>(wr[g]) * (b - a) / 2 * std::pow(q, Dim - 1 + extra) * w;
    }
  }
  const LD pi = std::numbers::pi_v<LD>;
  const LD sphere = half_line ? 1 : (Dim == 1 ? 2 : Dim == 2 ? 2 * pi : 4 * pi);
  return k.normalisation<Dim, LD>() * sphere * total;
}
}  // namespace

// Every constant in the library integrates to 1 (to 8 eps), and equals the twin's constant
// computed independently from its own profile by 50-digit quadrature (to 8 eps).
BOOST_AUTO_TEST_CASE(constants_by_quadrature) {
  const LD tol = 8 * std::numeric_limits<LD>::epsilon();
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    BOOST_TEST_CONTEXT(name) {
      BOOST_TEST(std::fabs(radial_moment<1>(k, 0) - 1) <= tol);
      BOOST_TEST(std::fabs(radial_moment<2>(k, 0) - 1) <= tol);
      BOOST_TEST(std::fabs(radial_moment<3>(k, 0) - 1) <= tol);
      BOOST_TEST(std::fabs(k.normalisation<1, LD>() / static_cast<LD>(mfv::oracle::twin_normalisation(name, 1)) - 1) <= tol);
      BOOST_TEST(std::fabs(k.normalisation<2, LD>() / static_cast<LD>(mfv::oracle::twin_normalisation(name, 2)) - 1) <= tol);
      BOOST_TEST(std::fabs(k.normalisation<3, LD>() / static_cast<LD>(mfv::oracle::twin_normalisation(name, 3)) - 1) <= tol);
    }
  }
  // The widely copied 3D quintic constant 3/(359 pi) is 0.28 % off: the quadrature sees it.
  const auto q = Kernel::from_name("quintic");
  const LD wrong = 3 / (359 * std::numbers::pi_v<LD>);
  BOOST_TEST(std::fabs(radial_moment<3>(q, 0) * wrong / q.normalisation<3, LD>() - 1) > 1e-3L);
}

// Closed forms of DESIGN.md section 4 for the cubic spline (h = 1): half-line moments
// int_0^2 q^n W dq = 1/2, 7/30, 1/6, 31/210, 3/20 (n = 0..4) and the per-axis second moment
// int x^2 W dV = 1/3, 31/98, 3/10 in 1, 2, 3 D.
BOOST_AUTO_TEST_CASE(cubic_closed_form_moments) {
  const auto k = Kernel::from_name("cubic");
  const LD half[5] = {1.0L / 2, 7.0L / 30, 1.0L / 6, 31.0L / 210, 3.0L / 20};
  const LD tol = 8 * std::numeric_limits<LD>::epsilon();
  for (int n = 0; n <= 4; ++n) BOOST_TEST(std::fabs(radial_moment<1>(k, n, true) - half[n]) <= tol);
  BOOST_TEST(std::fabs(radial_moment<1>(k, 2) / 1 - 1.0L / 3) <= tol);
  BOOST_TEST(std::fabs(radial_moment<2>(k, 2) / 2 - 31.0L / 98) <= tol);
  BOOST_TEST(std::fabs(radial_moment<3>(k, 2) / 3 - 3.0L / 10) <= tol);
}

// Fine summation: sum_j W(x_j - x0) dx^d over a lattice of spacing dx = h / 16 around an
// arbitrary point. The error of a lattice sum of a compactly supported C^s function decays like
// (dx/h)^(s+2) (Poisson summation); the tolerance is 10 (dx/h)^(s+2), at least 1e-15.
BOOST_AUTO_TEST_CASE(lattice_sums) {
  const LD h = 1, dx = h / 16;
  for (const auto& name : kKernels) {
    const auto k = Kernel::from_name(name);
    const LD tol = std::max(10 * std::pow(dx / h, k.smoothness() + 2), 1e-15L);
    auto run = [&]<int Dim>(std::integral_constant<int, Dim>) {
      const int n = static_cast<int>(2 * k.support() * h / dx) + 3;
      Vec<Dim, LD> x0;
      for (int a = 0; a < Dim; ++a) x0[a] = 0.1234L * (a + 1) * dx;
      std::array<int, Dim> counts;
      counts.fill(n);
      const auto set = mfv::lattice<Dim, LD>(counts, dx, Vec<Dim, LD>::Constant(-(n / 2) * dx));
      LD sum = 0;
      for (const auto& x : set.positions) sum += k.value<Dim, LD>(Vec<Dim, LD>(x - x0), h);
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
    const auto deriv = [&](LD q, int m) {
      const auto d = k.visit([&](auto p) { return decltype(p)::template profile<3, LD>(q); });
      const LD v[4] = {d.w, d.dw, d.d2w, d.d3w};
      return v[m];
    };
    const LD eps = 1e-12L;
    bool jump_above = false;
    for (int knot = 0; knot <= k.support(); ++knot) {
      for (int m = 0; m <= std::min(3, k.smoothness() + 1); ++m) {
        const LD right = deriv(knot + eps, m);
        // At the origin the profile continues as an even function of q.
        const LD left = knot == 0 ? (m % 2 ? -deriv(eps, m) : deriv(eps, m)) : deriv(knot - eps, m);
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
    const auto at = table<3>(k, Vec<3, LD>(k.support(), 0, 0), 3);
    for (const LD v : at) BOOST_TEST(v == 0);
    // Just inside, the derivatives up to the smoothness order are tiny.
    const auto inside = table<1>(k, Vec<1, LD>(k.support() - 1e-6L), std::min(3, k.smoothness()));
    for (const LD v : inside) BOOST_TEST(std::fabs(v) < 1e-5L);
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
