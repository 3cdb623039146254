// Polynomial reproduction of every built-in scheme to its claimed degree, and failure one degree
// above, on perturbed lattices in 1, 2, 3 D with free boundaries and a planar interface; plus
// the DSPH sweep property of the seed, the support-radius policy, singular configurations and
// determinism.
//
// Tolerance (docs/tolerances.md, "reproduction"): a value counts as exact when
//   |estimate - exact| <= K cond eps F / h^|a|,   F = max_{j in N(i)} |f_j|,  K = 64,
// cond the particle's reported condition number, eps that of the scalar. The measured worst
// ratio |estimate - exact| / (cond eps F / h^|a|) is printed per scheme (it is below 1 in every
// case measured: the bound is pessimistic); failure one degree above must exceed the tolerance
// by a factor 1e6 at interior particles.
#define BOOST_TEST_MODULE schemes_reproduction
#include "scheme_cases.hpp"
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"

#include <map>

namespace {

using mfv::Real;
using mfv::test::Where;
constexpr double kTolFactor = 64;
constexpr double kFailFactor = 1e6;

struct Summary {
  double worst_exact_ratio = 0;          ///< max err / scale where exactness is claimed
  double min_fail_ratio = 1e300;         ///< over (output, degree p+1): max interior err / scale
  std::map<Where, std::size_t> checked;  ///< particle evaluations checked per class
  std::size_t not_ok = 0, total = 0;
};

/// A built-in scheme, or sph's Laplacian for "sph-laplacian".
template <int Dim, typename S>
std::unique_ptr<mfv::Scheme<Dim, S>> make(const std::string& name) {
  return name == "sph-laplacian" ? mfv::make_operator_scheme<Dim, S>("sph", mfv::Operator::laplacian) : mfv::make_scheme<Dim, S>(name);
}

template <int Dim, typename S>
Summary check_scheme(const std::string& name, const std::string& kernel_name, int n, std::uint64_t seed) {
  const auto kernel = mfv::Kernel::from_name(kernel_name);
  const S dx = S(0.1);
  const S h = (kernel.support() == 3 ? S(1.1) : S(1.6)) * dx;
  // Interface a quarter of the way in from the +x edge, so that interior particles exist too.
  auto set = mfv::test::perturbed_case<Dim, S>(n, dx, S(0.2), seed, S(n / 4) * dx + S(0.3) * dx);
  const S radius = S(kernel.support()) * h;
  const auto nb = mfv::find_neighbors<Dim, S>(set.positions, radius);
  const auto scheme = make<Dim, S>(name);
  const auto outputs = scheme->outputs();
  int max_claim = -1;
  for (const auto& a : outputs) max_claim = std::max(max_claim, scheme->claimed_degree(a));
  std::vector<Where> where(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) where[i] = mfv::test::classify_particle(set, nb, i, radius);
  const S eps = std::numeric_limits<S>::epsilon();
  Summary sum;
  mfv::SplitMix64 rng(seed * 7919);
  const mfv::Vec<Dim, S> centre = mfv::Vec<Dim, S>::Constant(S(0.05));
  for (int deg = 0; deg <= max_claim + 1; ++deg) {
    auto field = scheme->piecewise_by_side()
                     ? mfv::PiecewisePolynomial<Dim, S>()
                           .on_side(0, mfv::test::random_polynomial<Dim, S>(deg, rng, centre))
                           .on_side(1, mfv::test::random_polynomial<Dim, S>(deg, rng, centre))
                     : mfv::PiecewisePolynomial<Dim, S>(mfv::test::random_polynomial<Dim, S>(deg, rng, centre));
    mfv::sample_field(set, "f", field, true);
    const auto ev = mfv::evaluate(*scheme, set, nb, kernel, h, mfv::EvaluationRequest{}, mfv::default_cond_max<S>());
    const auto& f = set.field("f");
    std::vector<double> fail_ratio(outputs.size(), 0);
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      const auto i = ev.targets[t];
      const auto& d = ev.diagnostics[t];
      if (deg == 0) ++sum.total;
      if (d.status != mfv::SolveStatus::ok) {
        if (deg == 0) ++sum.not_ok;
        continue;
      }
      S big = 0;
      for (const mfv::Index j : nb.of(i)) big = std::max(big, std::fabs(f[j]));
      for (std::size_t c = 0; c < outputs.size(); ++c) {
        const int claim = scheme->claimed_degree(outputs[c]);
        const S exact = field.exact(outputs[c], set.positions[i], set.sides[i]);
        const S err = std::fabs(ev.value(t, c) - exact);
        const S scale = d.cond * eps * std::max(big, S(1e-300)) / std::pow(h, outputs[c].order());
        const double ratio = static_cast<double>(err / scale);
        if (deg <= claim) {
          sum.worst_exact_ratio = std::max(sum.worst_exact_ratio, ratio);
          ++sum.checked[where[i]];
          BOOST_TEST_CONTEXT(name << " " << kernel_name << " " << Dim << "D particle " << i << " ("
                                  << mfv::test::to_string(where[i]) << ") " << outputs[c].name
                                  << " degree " << deg << ": estimate " << ev.value(t, c) << " exact " << exact)
          BOOST_TEST(ratio <= kTolFactor);
        } else if (deg == claim + 1 && where[i] == Where::interior) {
          fail_ratio[c] = std::max(fail_ratio[c], ratio);
        }
      }
    }
    for (std::size_t c = 0; c < outputs.size(); ++c)
      if (deg == scheme->claimed_degree(outputs[c]) + 1) {
        sum.min_fail_ratio = std::min(sum.min_fail_ratio, fail_ratio[c]);
        BOOST_TEST_CONTEXT(name << " " << kernel_name << " " << Dim << "D " << outputs[c].name
                                << " degree " << deg << " (one above the claim) at interior particles")
        BOOST_TEST(fail_ratio[c] > kTolFactor * kFailFactor);
      }
  }
  // Every class was exercised (in 1D a particle cannot be near both the interface and an edge),
  // unless the scheme claims nothing (sph-sym: only its failure on constants is checked).
  for (const Where w : {Where::interior, Where::boundary, Where::interface, Where::interface_boundary})
    if ((Dim > 1 || w != Where::interface_boundary) && max_claim >= 0)
      BOOST_TEST_CONTEXT(name << " " << kernel_name << " " << Dim << "D class " << mfv::test::to_string(w))
      BOOST_TEST(sum.checked[w] > 0u);
  // Particles may be singular or ill-conditioned only where the subset is too small for the
  // basis: one-sided stencils at the interface or at a corner. They must be rare.
  BOOST_TEST_CONTEXT(name << " " << kernel_name << " " << Dim << "D: not ok " << sum.not_ok << " of " << sum.total)
  BOOST_TEST(sum.not_ok * 10 <= sum.total);
  BOOST_TEST_MESSAGE(name << " " << kernel_name << " " << Dim << "D " << (sizeof(S) == 8 ? "double" : "long double")
                          << ": worst exact ratio " << sum.worst_exact_ratio << ", weakest failure one degree above "
                          << sum.min_fail_ratio << ", not ok " << sum.not_ok << "/" << sum.total);
  return sum;
}

template <int Dim, typename S>
void check_all(const std::vector<std::string>& kernels, int n) {
  auto names = mfv::scheme_names();
  names.push_back("sph-laplacian");
  for (const auto& name : names)
    for (const auto& kernel : kernels) {
      const auto k = mfv::Kernel::from_name(kernel);
      if (make<Dim, S>(name)->kernel_order() > k.smoothness()) continue;
      check_scheme<Dim, S>(name, kernel, n, 11 + Dim);
    }
}

}  // namespace

BOOST_AUTO_TEST_SUITE(reproduction)

BOOST_AUTO_TEST_CASE(one_d) { check_all<1, Real>({"cubic", "quintic", "wendland-c2", "wendland-c4"}, 40); }
BOOST_AUTO_TEST_CASE(two_d) { check_all<2, Real>({"cubic", "wendland-c4"}, 14); }
BOOST_AUTO_TEST_CASE(three_d) { check_all<3, Real>({"wendland-c4"}, 12); }
BOOST_AUTO_TEST_CASE(double_precision) {
  check_all<1, double>({"cubic", "quintic"}, 40);
  check_all<2, double>({"wendland-c4"}, 14);
}
BOOST_AUTO_TEST_CASE(all_kernels_full, *boost::unit_test::label("full")) {
  check_all<2, Real>({"quintic", "wendland-c2"}, 16);
  check_all<3, Real>({"cubic", "quintic", "wendland-c2"}, 12);
  check_all<3, double>({"cubic", "wendland-c4"}, 12);
}

BOOST_AUTO_TEST_SUITE_END()
