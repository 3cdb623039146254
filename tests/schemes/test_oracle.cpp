// The reference library against its independent 50-digit twin (tests/common/oracle.hpp) on
// perturbed 1D/2D/3D particle sets with an interface and free boundaries, every scheme and
// kernel, a field that no scheme reproduces (a different random quartic on each side).
//
// Criterion: where the system is well conditioned (reported cond < 1e6 in the scaled
// basis) every output agrees with the twin to at least 15 significant digits, measured against
// the magnitude of the sum that produced it, S_a = sum_j |phi_j^a g_j| (a value that cancels to
// nearly zero cannot carry more digits than its terms); and to 15 digits relative to the value
// itself wherever |value| >= 0.1 S_a (at most one digit lost to cancellation). The worst
// digits found are printed. The same with per-particle smoothing lengths in every h mode.
#define BOOST_TEST_MODULE schemes_oracle
#include "mfv/oracle/twin.hpp"
#include "scheme_cases.hpp"
#include "test_support.hpp"

#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"

namespace {

using mfv::Real;
using mfv::oracle::Float50;

struct Digits {
  double against_sum = 100, against_value = 100;
  std::size_t compared = 0, skipped_conditioning = 0;
};

template <int Dim>
Digits compare(const std::string& kernel_name, int n, Real h_over_dx, std::size_t max_targets, std::uint64_t seed,
               const std::string& mode = "") {
  const auto kernel = mfv::Kernel::from_name(kernel_name);
  const Real dx = 0.1L, h = h_over_dx * dx;
  auto set = mfv::test::perturbed_case<Dim, Real>(n, dx, 0.25L, seed, Real(n / 4) * dx + 0.01L);
  mfv::SplitMix64 rng(seed + 100);
  const mfv::Vec<Dim, Real> centre = mfv::Vec<Dim, Real>::Constant(0.02L);
  const auto field = mfv::PiecewisePolynomial<Dim, Real>()
                         .on_side(0, mfv::test::random_polynomial<Dim, Real>(4, rng, centre))
                         .on_side(1, mfv::test::random_polynomial<Dim, Real>(4, rng, centre));
  mfv::sample_field(set, "f", field, true);
  // Per-particle h (mode given): graded across the set, 0.9 h to 1.3 h, with a little noise so
  // that no pair sits exactly at a pair radius.
  if (!mode.empty()) {
    Real lo = set.positions[0][0], hi = lo;
    for (const auto& x : set.positions) lo = std::min(lo, x[0]), hi = std::max(hi, x[0]);
    for (const auto& x : set.positions)
      set.h.push_back(h * (0.9L + 0.35L * (x[0] - lo) / (hi - lo) + 0.05L * rng.uniform<Real>()));
  }
  // Twin inputs: exact copies of the long double data.
  mfv::oracle::TwinParticles<Dim> twin;
  const auto& f = set.field("f");
  const auto prior_names = mfv::prior_gradient_columns<Dim>("f");
  for (std::size_t j = 0; j < set.size(); ++j) {
    std::array<Float50, Dim> x, g;
    for (int a = 0; a < Dim; ++a) {
      x[a] = set.positions[j][a];
      g[a] = set.field(prior_names[a])[j];
    }
    twin.x.push_back(x);
    twin.prior.push_back(g);
    twin.volume.push_back(set.volumes[j]);
    twin.side.push_back(set.sides[j]);
    twin.f.push_back(f[j]);
    if (!mode.empty()) twin.h.push_back(set.h[j]);
  }
  // Targets spread over the set (every particle when the set is small).
  std::vector<mfv::Index> targets;
  const std::size_t stride = std::max<std::size_t>(1, set.size() / max_targets);
  for (std::size_t i = stride / 2; i < set.size(); i += stride) targets.push_back(static_cast<mfv::Index>(i));
  std::vector<mfv::oracle::TwinStencil<Dim>> stencils;
  for (const auto i : targets)
    stencils.push_back(mode.empty() ? mfv::oracle::twin_stencil<Dim>(kernel_name, twin, Float50(h), i)
                                    : mfv::oracle::twin_stencil_variable<Dim>(kernel_name, twin, mode, i));
  const mfv::Smoothing<Real> smoothing =
      mode.empty() ? mfv::Smoothing<Real>(h) : mfv::Smoothing<Real>::variable(mfv::parse_h_mode(mode, "test"));
  Digits dig;
  // Every built-in scheme, and sph's Laplacian (the twin's "sph-laplacian").
  auto names = mfv::scheme_names();
  names.push_back("sph-laplacian");
  for (const auto& name : names) {
    const auto scheme = name == "sph-laplacian" ? mfv::make_operator_scheme<Dim, Real>("sph", mfv::Operator::laplacian)
                                                : mfv::make_scheme<Dim, Real>(name);
    if (scheme->kernel_order() > kernel.smoothness()) continue;
    mfv::EvaluationRequest req;
    req.targets = targets;
    const auto ev = mfv::evaluate(*scheme, set, kernel, smoothing, req, mfv::default_cond_max<Real>());
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const auto& d = ev.diagnostics[t];
      const auto tw = mfv::oracle::twin_evaluate<Dim>(name, stencils[t], twin, Float50(mode.empty() ? h : set.h[targets[t]]));
      BOOST_TEST_CONTEXT(name << " " << kernel_name << " " << Dim << "D particle " << targets[t] << (mode.empty() ? "" : " h-mode " + mode)) {
        // The library never reports a number where the twin finds the system singular.
        if (tw.singular) BOOST_TEST(d.status != mfv::SolveStatus::ok);
        if (d.status != mfv::SolveStatus::ok || tw.singular) continue;
        if (!(d.cond < 1e6L)) {
          ++dig.skipped_conditioning;
          continue;
        }
        BOOST_TEST(d.n_neighbors == static_cast<int>(stencils[t].nb.size()));
        BOOST_TEST(tw.value.size() == ev.outputs.size());
        for (std::size_t c = 0; c < ev.outputs.size(); ++c) {
          const Float50 diff = boost::multiprecision::abs(Float50(ev.value(t, c)) - tw.value[c]);
          const Float50 value = boost::multiprecision::abs(tw.value[c]);
          const Float50 sum = std::max(tw.scale[c], value);
          const double by_sum = diff == 0 ? 40.0 : static_cast<double>(-boost::multiprecision::log10(diff / sum));
          dig.against_sum = std::min(dig.against_sum, by_sum);
          BOOST_TEST_CONTEXT(ev.outputs[c].name << ": library " << ev.value(t, c) << ", twin "
                                                                       << tw.value[c].str(25) << ", cond " << d.cond)
          BOOST_TEST(by_sum >= 15.0);
          if (value >= Float50(0.1) * sum) {
            const double by_value = diff == 0 ? 40.0 : static_cast<double>(-boost::multiprecision::log10(diff / value));
            dig.against_value = std::min(dig.against_value, by_value);
            BOOST_TEST(by_value >= 15.0);
          }
          ++dig.compared;
        }
      }
    }
  }
  BOOST_TEST(dig.compared > 0u);
  BOOST_TEST_MESSAGE(kernel_name << " " << Dim << "D" << (mode.empty() ? "" : ", per-particle h, " + mode) << ": " << dig.compared << " outputs compared, fewest digits "
                                 << dig.against_sum << " (against the sum) and " << dig.against_value
                                 << " (against the value); " << dig.skipped_conditioning << " skipped with cond >= 1e6");
  return dig;
}

}  // namespace

BOOST_AUTO_TEST_CASE(one_d) {
  for (const auto& k : {"cubic", "quintic", "wendland-c2", "wendland-c4"})
    compare<1>(k, 24, std::string(k) == "quintic" ? 1.1L : 1.6L, 24, 1);
}
BOOST_AUTO_TEST_CASE(two_d) {
  compare<2>("cubic", 12, 1.5L, 24, 2);
  compare<2>("wendland-c4", 12, 1.5L, 16, 3);
}
BOOST_AUTO_TEST_CASE(three_d) { compare<3>("wendland-c4", 8, 1.3L, 8, 4); }
// Per-particle h in every mode: the library's pair kernels, rescaled into h_i's frame, against
// the twin's built from their definitions.
BOOST_AUTO_TEST_CASE(variable_h_every_mode) {
  for (const auto* mode : {"gather", "scatter", "mean", "average"}) {
    compare<1>("quintic", 24, 1.2L, 24, 21, mode);
    compare<2>("wendland-c4", 12, 1.5L, 12, 22, mode);
    compare<3>("cubic", 8, 1.4L, 6, 23, mode);
  }
}
BOOST_AUTO_TEST_CASE(all_kernels_full, *boost::unit_test::label("full")) {
  compare<2>("quintic", 14, 1.1L, 40, 5);
  compare<2>("wendland-c2", 14, 1.5L, 40, 6);
  compare<3>("cubic", 9, 1.3L, 24, 7);
  compare<3>("quintic", 9, 0.95L, 16, 8);
  compare<3>("wendland-c2", 9, 1.3L, 24, 9);
  compare<3>("wendland-c4", 10, 1.4L, 30, 10);
}
