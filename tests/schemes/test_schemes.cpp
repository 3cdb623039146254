// Behaviour of the schemes beyond plain reproduction: what separates the interface schemes from
// the others, the seed's DSPH sweep property, singular configurations and refusals, the
// support-radius policy, determinism.
#define BOOST_TEST_MODULE schemes
#include "scheme_cases.hpp"
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"

#include <memory>



namespace {
using mfv::Real;
using mfv::test::Where;
const Real kEps = std::numeric_limits<Real>::epsilon();

template <int Dim>
mfv::Evaluation<Dim, Real> run(const std::string& scheme, const mfv::ParticleSet<Dim, Real>& set, const std::string& kernel,
                             Real h, std::vector<mfv::Index> targets = {}) {
  mfv::EvaluationRequest req;
  req.targets = std::move(targets);
  return mfv::evaluate(*mfv::make_scheme<Dim, Real>(scheme), set, mfv::Kernel::from_name(kernel), h, req,
                       mfv::default_cond_max<Real>());
}

/// Largest |estimate - exact| of output c over the particles of class `w`.
template <int Dim>
Real max_error(const mfv::Evaluation<Dim, Real>& ev, const mfv::ParticleSet<Dim, Real>& set,
             const mfv::PiecewisePolynomial<Dim, Real>& f, const std::vector<Where>& where, Where w) {
  Real worst = 0;
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const auto i = ev.targets[t];
    if (where[i] != w || ev.diagnostics[t].status != mfv::SolveStatus::ok) continue;
    for (std::size_t c = 0; c < ev.outputs.size(); ++c)
      worst = std::max(worst, std::fabs(ev.value(t, c) - f.exact(ev.outputs[c], set.positions[i], set.sides[i])));
  }
  return worst;
}
}  // namespace

// At interface particles a field that jumps (a different polynomial on each side) is reproduced
// by rdsph-k and dsph but not by rsph-k, cspm or shepard: this is what the side labels buy.
BOOST_AUTO_TEST_CASE(interface_schemes_separate_from_the_others) {
  auto set = mfv::test::perturbed_case<2, Real>(14, 0.1L, 0.2L, 5, 0.03L);
  const Real h = 0.16L;
  const auto nb = mfv::find_neighbors<2, Real>(set.positions, 2 * h);
  std::vector<Where> where(set.size());
  for (std::size_t i = 0; i < set.size(); ++i) where[i] = mfv::test::classify_particle(set, nb, i, 2 * h);
  mfv::SplitMix64 rng(3);
  const mfv::Vec<2, Real> centre = mfv::Vec<2, Real>::Zero();
  for (int k = 1; k <= 2; ++k) {
    const auto jump = mfv::PiecewisePolynomial<2, Real>()
                          .on_side(0, mfv::test::random_polynomial<2, Real>(k, rng, centre))
                          .on_side(1, mfv::test::random_polynomial<2, Real>(k, rng, centre));
    mfv::sample_field(set, "f", jump, true);
    const std::string rd = "rdsph" + std::to_string(k), rs = "rsph" + std::to_string(k);
    const Real scale = 1e-14L;  // far above round-off (cond <= 1e3 here), far below the jump errors
    BOOST_TEST(max_error(run<2>(rd, set, "cubic", h), set, jump, where, Where::interface) < scale);
    BOOST_TEST(max_error(run<2>(rs, set, "cubic", h), set, jump, where, Where::interface) > 1e-3L);
    BOOST_TEST(max_error(run<2>(rs, set, "cubic", h), set, jump, where, Where::interior) < scale);
  }
  const auto linear_jump = mfv::PiecewisePolynomial<2, Real>()
                               .on_side(0, mfv::Polynomial<2, Real>::parse("1 + 2*x - y"))
                               .on_side(1, mfv::Polynomial<2, Real>::parse("-3 + 0.5*x + 4*y"));
  mfv::sample_field(set, "f", linear_jump, true);
  // Gradient (output 1, 2) of dsph is exact with the exact prior; cspm's is not.
  const auto gradient_error = [&](const std::string& scheme) {
    const auto ev = run<2>(scheme, set, "cubic", h);
    Real worst = 0;
    for (std::size_t t = 0; t < ev.targets.size(); ++t)
      if (where[ev.targets[t]] == Where::interface)
        for (std::size_t c = 1; c < 3; ++c)
          worst = std::max(worst, std::fabs(ev.value(t, c) - linear_jump.exact(ev.outputs[c], set.positions[ev.targets[t]],
                                                                                     set.sides[ev.targets[t]])));
    return worst;
  };
  BOOST_TEST(gradient_error("dsph") < 1e-14L);
  BOOST_TEST(gradient_error("dsph-fixed") < 1e-14L);
  BOOST_TEST(gradient_error("cspm") > 1e-2L);
  BOOST_TEST(gradient_error("sph") > 1e-2L);
}

// Yan & Xu sec. 3.1, 3.2 (Figs. 2, 3): with particles 11 and 12 moved by m in [-0.5, 0.5) and n
// in [-0.5, 1), DSPH gives f(10) and f'(10) exactly for eq. 13 (100 | -x^2) and eq. 15
// (10x | -x^2): the other side never enters (eq. 14, 16).
BOOST_AUTO_TEST_CASE(seed_dsph_sweep_is_exact) {
  int points = 0;
  for (int a = -5; a < 5; ++a)
    for (int b = -5; b < 10; ++b) {
      auto set = mfv::seed::fig2<Real>(a / 10.0L, b / 10.0L);
      mfv::sample_field(set, "f", mfv::seed_function<1, Real>("eq13"), true);
      const auto v = run<1>("dsph", set, "cubic", 1.5L, {9});
      BOOST_TEST(std::fabs(v.value(0, 0) - 100) <= 16 * kEps * 100);
      BOOST_TEST(std::fabs(v.value(0, 1) - 0) <= 16 * kEps * 100);
      mfv::sample_field(set, "f", mfv::seed_function<1, Real>("eq15"), true);
      const auto d = run<1>("dsph", set, "cubic", 1.5L, {9});
      BOOST_TEST(std::fabs(d.value(0, 1) - 10) <= 16 * kEps * 100);
      ++points;
    }
  BOOST_TEST(points == 150);
}

// Second order with too few same-side neighbours is singular: reported per particle, no value.
BOOST_AUTO_TEST_CASE(singular_configuration_is_reported) {
  auto set = mfv::seed::fig4<Real>();
  mfv::sample_field(set, "f", mfv::seed_function<1, Real>("eq30"), true);
  // h = 0.6: support 1.2, particle 11 sees 10, 11, 12 and only 11, 12 on its side.
  const auto ev = run<1>("rdsph2", set, "cubic", 0.6L, {10, 4});
  BOOST_TEST(ev.diagnostics[0].status == mfv::SolveStatus::singular);
  BOOST_TEST(ev.diagnostics[0].n_used == 2);
  BOOST_TEST(ev.diagnostics[0].n_unknowns == 3);
  BOOST_TEST(ev.diagnostics[0].n_neighbors == 3);
  BOOST_TEST(ev.diagnostics[0].n_same_side == 2);
  BOOST_TEST(std::isnan(ev.value(0, 0)));
  BOOST_TEST(ev.diagnostics[1].status == mfv::SolveStatus::ok);  // particle 5: 4, 5, 6 on its side
  BOOST_TEST(ev.n_not_ok() == 1u);
  // rsph2 uses all three neighbours and is fine there.
  const auto all = run<1>("rsph2", set, "cubic", 0.6L, {10});
  BOOST_TEST(all.diagnostics[0].status == mfv::SolveStatus::ok);
  // A low threshold turns a well-posed particle into an ill-conditioned one, with no value.
  mfv::EvaluationRequest req;
  req.targets = {10};
  const auto strict = mfv::evaluate(*mfv::make_scheme<1, Real>("rdsph2"), set, mfv::Kernel::from_name("cubic"), 1.5L, req, 10.0L);
  BOOST_TEST(strict.diagnostics[0].status == mfv::SolveStatus::ill_conditioned);
  BOOST_TEST(std::isnan(strict.value(0, 1)));
}

// The lower-order fallback (opt-in): only where the scheme fails, the values are exactly those of
// the lower-order scheme run on its own (same bits), the higher derivatives stay NaN, what the
// requested scheme reported is kept, and every fallback is counted.
BOOST_AUTO_TEST_CASE(lower_order_fallback) {
  auto set = mfv::seed::fig4<Real>();
  mfv::sample_field(set, "f", mfv::seed_function<1, Real>("eq30"), true);
  const auto kernel = mfv::Kernel::from_name("cubic");
  const auto eval = [&](const std::string& scheme, mfv::Fallback fb, Real cond_max) {
    mfv::EvaluationRequest req;
    req.fallback = fb;
    return mfv::evaluate(*mfv::make_scheme<1, Real>(scheme), set, kernel, 0.6L, req, cond_max);
  };
  const Real cmax = mfv::default_cond_max<Real>();
  const auto plain = eval("rdsph2", mfv::Fallback::none, cmax);
  const auto with = eval("rdsph2", mfv::Fallback::lower_order, cmax);
  const auto first = eval("rdsph1", mfv::Fallback::none, cmax);
  BOOST_TEST(plain.n_not_ok() > 0u);  // the configuration must exercise the fallback
  BOOST_TEST(with.fallback_schemes == std::vector<std::string>{"rdsph1"});
  BOOST_TEST(with.fallback_outputs == std::vector<std::size_t>{2});
  std::size_t fell_back = 0;
  for (std::size_t t = 0; t < set.size(); ++t) {
    const auto& d = with.diagnostics[t];
    const bool failed = plain.diagnostics[t].status != mfv::SolveStatus::ok;
    BOOST_TEST(with.primary[t].status == plain.diagnostics[t].status);
    if (!failed) {
      BOOST_TEST(d.fallback == 0);
      for (std::size_t c = 0; c < 3; ++c) BOOST_TEST(with.value(t, c) == plain.value(t, c));
      continue;
    }
    BOOST_TEST_CONTEXT("particle " << t) {
      BOOST_TEST(first.diagnostics[t].status == mfv::SolveStatus::ok);  // rdsph1 needs 2 same-side particles
      BOOST_TEST(d.fallback == 1);
      BOOST_TEST(d.status == mfv::SolveStatus::ok);
      BOOST_TEST(d.cond == first.diagnostics[t].cond);
      BOOST_TEST(d.n_unknowns == first.diagnostics[t].n_unknowns);
      for (std::size_t c = 0; c < 2; ++c) BOOST_TEST(with.value(t, c) == first.value(t, c));
      BOOST_TEST(std::isnan(with.value(t, 2)));  // d_xx: rdsph1 does not estimate it
    }
    ++fell_back;
  }
  BOOST_TEST(fell_back == plain.n_not_ok());
  BOOST_TEST(with.n_fallback() == fell_back);
  BOOST_TEST(with.n_not_ok() == 0u);
  // A fallback that fails too leaves the particle without values, with the requested scheme's
  // diagnostics (cond_max 1.5 is below every cond here).
  const auto strict = eval("rdsph2", mfv::Fallback::lower_order, 1.5L);
  BOOST_TEST(strict.n_not_ok() > 0u);
  for (std::size_t t = 0; t < set.size(); ++t)
    if (strict.diagnostics[t].status != mfv::SolveStatus::ok) {
      BOOST_TEST(strict.diagnostics[t].fallback == 0);
      BOOST_TEST(strict.diagnostics[t].cond == strict.primary[t].cond);
      BOOST_TEST(std::isnan(strict.value(t, 0)));
    }
  // rsph3 walks the whole chain; schemes without a lower order refuse the request.
  const auto chain = mfv::lower_order_chain<1, Real>("rsph3");
  BOOST_TEST(chain.size() == 2u);
  BOOST_TEST(chain.back()->name() == "rsph1");
  const auto chain_of = [](const std::string& s) { return mfv::lower_order_chain<1, Real>(s); };
  for (const std::string s : {"cspm", "dsph", "shepard", "sph", "rsph1", "rdsph1", "rdsph9", "mls"})
    BOOST_CHECK_THROW(chain_of(s), mfv::InputError);
  BOOST_CHECK_THROW(eval("cspm", mfv::Fallback::lower_order, cmax), mfv::InputError);
}

BOOST_AUTO_TEST_CASE(refusals) {
  auto set = mfv::seed::fig4<Real>();
  mfv::sample_field(set, "f", mfv::seed_function<1, Real>("eq30"), false);
  const auto refused = [&](const std::string& scheme, const std::string& kernel, const std::string& what) {
    try {
      run<1>(scheme, set, kernel, 1.5L);
    } catch (const std::exception& e) {
      BOOST_TEST_CONTEXT(e.what()) BOOST_TEST(std::string(e.what()).find(what) != std::string::npos);
      return;
    }
    BOOST_ERROR("no error for " << scheme << " / " << kernel);
  };
  refused("rsph3", "cubic", "scheme rsph3 uses kernel derivatives of order 3 as test functions, but kernel cubic is only C2");
  refused("rdsph3", "wendland-c2", "kernel wendland-c2 is only C2");
  refused("dsph", "cubic", "scheme dsph needs the prior gradient of field 'f' in column 'f_x'");
  refused("rsph4", "quintic", "unknown scheme 'rsph4'");
  BOOST_CHECK_THROW(run<1>("rsph3", set, "quintic", 1.5L, {20}), mfv::InputError);
  BOOST_CHECK_THROW(run<1>("rsph1", set, "quintic", 0.0L), mfv::InputError);
}

// A particle at exactly the support radius (W and every used derivative zero) changes no value:
// lists that include it give bit-identical results.
BOOST_AUTO_TEST_CASE(particle_at_support_radius_changes_nothing) {
  auto set = mfv::lattice<2, Real>({9, 9}, 0.25L, mfv::Vec<2, Real>::Zero());
  for (std::size_t j = 0; j < set.size(); ++j) set.sides[j] = set.positions[j][0] >= 1 ? 1 : 0;
  mfv::sample_field(set, "f", mfv::PiecewisePolynomial<2, Real>(mfv::Polynomial<2, Real>::parse("x^3 - 2*x*y + y^2 + 1")), true);
  const Real h = 0.25L;  // support 2h = 0.5 = exactly two lattice spacings
  const auto kernel = mfv::Kernel::from_name("cubic");
  const auto strict = mfv::find_neighbors<2, Real>(set.positions, 2 * h);
  const auto inclusive = mfv::find_neighbors_brute_force<2, Real>(set.positions, std::nextafter(2 * h, 1.0L));
  BOOST_TEST(inclusive.indices.size() > strict.indices.size());
  for (const auto& name : mfv::scheme_names()) {
    const auto scheme = mfv::make_scheme<2, Real>(name);
    if (scheme->kernel_order() > kernel.smoothness()) continue;
    const auto a = mfv::evaluate(*scheme, set, strict, kernel, h, {}, mfv::default_cond_max<Real>());
    const auto b = mfv::evaluate(*scheme, set, inclusive, kernel, h, {}, mfv::default_cond_max<Real>());
    BOOST_TEST_CONTEXT(name) BOOST_TEST(mfv::test::same_bits(a.values, b.values));
  }
}

// Same input, same bits: repeated runs, and the cell list against the brute-force lists.
BOOST_AUTO_TEST_CASE(deterministic) {
  auto set = mfv::test::perturbed_case<3, Real>(7, 0.1L, 0.25L, 9, 0.0L);
  mfv::sample_field(set, "f", mfv::PiecewisePolynomial<3, Real>(mfv::Polynomial<3, Real>::parse("x*y*z + x^2 - z + 3")), true);
  const auto kernel = mfv::Kernel::from_name("wendland-c4");
  const Real h = 0.13L;
  const auto fast = mfv::find_neighbors<3, Real>(set.positions, 2 * h);
  const auto slow = mfv::find_neighbors_brute_force<3, Real>(set.positions, 2 * h);
  for (const auto& name : {"cspm", "rdsph2", "rsph3"}) {
    const auto scheme = mfv::make_scheme<3, Real>(name);
    const auto a = mfv::evaluate(*scheme, set, fast, kernel, h, {}, mfv::default_cond_max<Real>());
    const auto b = mfv::evaluate(*scheme, set, slow, kernel, h, {}, mfv::default_cond_max<Real>());
    const auto c = mfv::evaluate(*scheme, set, kernel, h, {}, mfv::default_cond_max<Real>());
    BOOST_TEST(mfv::test::same_bits(a.values, b.values));
    BOOST_TEST(mfv::test::same_bits(a.values, c.values));
  }
}

// The scaled basis keeps the systems well conditioned: cond ~ 10 in the interior and at most
// ~1e3 at boundaries for second order in 2D, independent of dx (docs/mathematics.md, "Schemes").
BOOST_AUTO_TEST_CASE(scaled_basis_conditioning) {
  for (const Real dx : {0.1L, 0.001L}) {
    auto set = mfv::test::perturbed_case<2, Real>(16, dx, 0.0L, 1, 100.0L);
    mfv::sample_field(set, "f", mfv::PiecewisePolynomial<2, Real>(mfv::Polynomial<2, Real>::parse("x")), false);
    const auto ev = run<2>("rsph2", set, "cubic", 1.5L * dx);
    Real interior = 0, worst = 0;
    const auto nb = mfv::find_neighbors<2, Real>(set.positions, 3 * dx);
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      worst = std::max(worst, ev.diagnostics[t].cond);
      if (mfv::test::classify_particle(set, nb, ev.targets[t], 3 * dx) == Where::interior)
        interior = std::max(interior, ev.diagnostics[t].cond);
    }
    BOOST_TEST_MESSAGE("dx = " << dx << ": rsph2 cond interior <= " << interior << ", overall <= " << worst);
    BOOST_TEST(interior < 100);
    BOOST_TEST(worst < 1e4L);
  }
}

// The effective weights reproduce evaluate() to round-off, for every scheme (dsph through its
// prior weights too), in 1, 2, 3 D.
template <int Dim>
void check_weights_match_evaluate(const std::string& kernel_name) {
  auto set = mfv::test::perturbed_case<Dim, Real>(Dim == 3 ? 6 : 10, 0.1L, 0.2L, 21, 0.05L);
  mfv::SplitMix64 rng(5);
  const auto field = mfv::PiecewisePolynomial<Dim, Real>()
                         .on_side(0, mfv::test::random_polynomial<Dim, Real>(4, rng, mfv::Vec<Dim, Real>::Zero()))
                         .on_side(1, mfv::test::random_polynomial<Dim, Real>(3, rng, mfv::Vec<Dim, Real>::Zero()));
  mfv::sample_field(set, "f", field, true);
  const auto kernel = mfv::Kernel::from_name(kernel_name);
  const Real h = 0.15L;
  const auto nb = mfv::find_neighbors<Dim, Real>(set.positions, kernel.support() * h);
  const auto& f = set.field("f");
  const auto prior_names = mfv::prior_gradient_columns<Dim>("f");
  for (const auto& name : mfv::scheme_names()) {
    const auto scheme = mfv::make_scheme<Dim, Real>(name);
    if (scheme->kernel_order() > kernel.smoothness()) continue;
    const auto ev = mfv::evaluate(*scheme, set, nb, kernel, h, {}, mfv::default_cond_max<Real>());
    mfv::Stencil<Dim, Real> st;
    mfv::Weights<Dim, Real> w;
    Real worst = 0;
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      const auto i = ev.targets[t];
      mfv::build_stencil(set, nb, kernel, h, i, scheme->kernel_order(), st);
      const auto d = scheme->weights(st, w);
      BOOST_TEST((d.status == mfv::SolveStatus::singular) == (ev.diagnostics[t].status == mfv::SolveStatus::singular));
      if (ev.diagnostics[t].status != mfv::SolveStatus::ok) continue;
      BOOST_TEST(d.cond == ev.diagnostics[t].cond);
      for (std::size_t c = 0; c < ev.outputs.size(); ++c) {
        Real sum = 0, mag = 0;
        for (std::size_t k = 0; k < st.size(); ++k) {
          sum += w.at(c, k) * f[st.j[k]];
          mag += std::fabs(w.at(c, k) * f[st.j[k]]);
        }
        for (int b = 0; b < Dim; ++b) {
          const Real term = w.prior[c * Dim + static_cast<std::size_t>(b)] * set.field(prior_names[static_cast<std::size_t>(b)])[i];
          sum += term;
          mag += std::fabs(term);
        }
        const Real ratio = std::fabs(sum - ev.value(t, c)) / (d.cond * kEps * std::max(mag, std::fabs(sum)));
        worst = std::max(worst, ratio);
        BOOST_TEST_CONTEXT(name << " " << Dim << "D particle " << i << " " << ev.outputs[c].name)
        BOOST_TEST(ratio <= 64);
      }
    }
    BOOST_TEST_MESSAGE(name << " " << kernel_name << " " << Dim << "D: weights vs evaluate, worst ratio to cond eps scale " << worst);
  }
}

BOOST_AUTO_TEST_CASE(weights_match_evaluate) {
  check_weights_match_evaluate<1>("quintic");
  check_weights_match_evaluate<2>("wendland-c4");
  check_weights_match_evaluate<3>("cubic");
}

// evaluate_fields() gives evaluate()'s bits for every field (the moment checks probe through
// it): the built-in schemes' overrides (systems built once for all fields) and the default
// (one evaluate() per field), here through a scheme that forwards evaluate() and does not override it.
namespace {
template <int Dim>
class Forwarding final : public mfv::Scheme<Dim, Real> {
 public:
  explicit Forwarding(std::unique_ptr<mfv::Scheme<Dim, Real>> s) : s_(std::move(s)) {}
  std::string name() const override { return s_->name(); }
  std::vector<mfv::Output<Dim>> outputs() const override { return s_->outputs(); }
  int claimed_degree(const mfv::Output<Dim>& a) const override { return s_->claimed_degree(a); }
  bool piecewise_by_side() const override { return s_->piecewise_by_side(); }
  int kernel_order() const override { return s_->kernel_order(); }
  bool needs_prior_gradient() const override { return s_->needs_prior_gradient(); }
  mfv::Diagnostics<Real> evaluate(const mfv::SchemeInput<Dim, Real>& in, std::span<Real> out) const override {
    return s_->evaluate(in, out);
  }
  mfv::Diagnostics<Real> weights(const mfv::Stencil<Dim, Real>& st, mfv::Weights<Dim, Real>& w) const override {
    return s_->weights(st, w);
  }

 private:
  std::unique_ptr<mfv::Scheme<Dim, Real>> s_;
};

template <int Dim>
void check_evaluate_fields(const std::string& kernel_name) {
  auto set = mfv::test::perturbed_case<Dim, Real>(Dim == 3 ? 6 : 10, 0.1L, 0.2L, 21, 0.05L);
  const auto kernel = mfv::Kernel::from_name(kernel_name);
  const Real h = 0.15L;
  const auto nb = mfv::find_neighbors<Dim, Real>(set.positions, kernel.support() * h);
  mfv::SplitMix64 rng(9);
  for (const auto& name : mfv::scheme_names()) {
    for (const bool forwarded : {false, true}) {
      std::unique_ptr<mfv::Scheme<Dim, Real>> scheme = mfv::make_scheme<Dim, Real>(name);
      if (forwarded) scheme = std::make_unique<Forwarding<Dim>>(std::move(scheme));
      if (scheme->kernel_order() > kernel.smoothness()) continue;
      const std::size_t n_out = scheme->outputs().size();
      mfv::Stencil<Dim, Real> st;
      std::size_t n_compared = 0, n_differing = 0;
      for (mfv::Index i = 0; i < static_cast<mfv::Index>(set.size()); i += 7) {
        mfv::build_stencil(set, nb, kernel, h, i, scheme->kernel_order(), st);
        const std::size_t m = st.size(), n_fields = 3;
        std::vector<Real> values(n_fields * m);
        for (auto& v : values) v = rng.uniform<Real>() - 0.5L;
        std::vector<mfv::Vec<Dim, Real>> priors(n_fields);
        for (auto& g : priors)
          for (int a = 0; a < Dim; ++a) g[a] = rng.uniform<Real>();
        std::vector<Real> got(n_fields * n_out, -1);
        std::vector<mfv::Diagnostics<Real>> diag(n_fields);
        scheme->evaluate_fields(st, n_fields, values, priors, got, diag);
        std::vector<Real> field(set.size(), 0.25L);  // off the stencil: never read
        for (std::size_t f = 0; f < n_fields; ++f) {
          for (std::size_t k = 0; k < m; ++k) field[st.j[k]] = values[f * m + k];
          mfv::SchemeInput<Dim, Real> in{st, field, std::nullopt};
          if (scheme->needs_prior_gradient()) in.prior_gradient = priors[f];
          std::vector<Real> want(n_out, -1);
          const auto d = scheme->evaluate(in, want);
          BOOST_TEST_CONTEXT(name << (forwarded ? " (default)" : "") << " " << Dim << "D particle " << i << " field " << f) {
            BOOST_TEST(d.status == diag[f].status);
            BOOST_TEST(mfv::test::same_value_bits(d.cond, diag[f].cond));
            BOOST_TEST(d.n_unknowns == diag[f].n_unknowns);
            if (d.status != mfv::SolveStatus::ok) continue;
            for (std::size_t o = 0; o < n_out; ++o) {
              ++n_compared;
              if (!mfv::test::same_value_bits(want[o], got[f * n_out + o])) ++n_differing;
            }
          }
        }
      }
      BOOST_TEST_CONTEXT(name << (forwarded ? " (default)" : "") << " " << Dim << "D") {
        BOOST_TEST(n_compared > 0u);
        BOOST_TEST(n_differing == 0u);
        // Spans shorter than n_fields fields are refused, not read past.
        std::vector<Real> short_values(st.size()), got(2 * n_out);
        const std::vector<mfv::Vec<Dim, Real>> priors(2, mfv::Vec<Dim, Real>::Zero());
        std::vector<mfv::Diagnostics<Real>> diag(2);
        BOOST_CHECK_THROW(scheme->evaluate_fields(st, 2, short_values, priors, got, diag), std::invalid_argument);
      }
    }
  }
}
}  // namespace

BOOST_AUTO_TEST_CASE(evaluate_fields_has_evaluates_bits) {
  check_evaluate_fields<1>("quintic");
  check_evaluate_fields<2>("wendland-c4");
  check_evaluate_fields<3>("cubic");
}

// The operators' C++ API (mfv/schemes/operator.hpp) on a perturbed lattice with random quadratic
// components: rsph2's divergence, curl and Laplacian (trace) and fatehi-manzari's Laplacian are
// exact to round-off, K cond eps F / h^|a| with K = 64 and F = max |u_c| (the reproduction test's
// bound); the columns are the combinations of the per-component evaluations; a scheme without
// the outputs an operator needs, or the wrong number of fields, is refused.
BOOST_AUTO_TEST_CASE(operators_api) {
  constexpr int Dim = 2;
  const Real dx = 0.1L, h = 1.5L * dx;
  auto set = mfv::test::perturbed_case<Dim, Real>(12, dx, 0.2L, 21, 100);
  const auto kernel = mfv::Kernel::from_name("wendland-c4");
  const auto nb = mfv::find_neighbors<Dim, Real>(set.positions, Real(kernel.support()) * h);
  mfv::SplitMix64 rng(5);
  const mfv::Vec<Dim, Real> centre = mfv::Vec<Dim, Real>::Constant(0.3L);
  const auto u = mfv::PiecewisePolynomial<Dim, Real>(mfv::test::random_polynomial<Dim, Real>(2, rng, centre));
  const auto v = mfv::PiecewisePolynomial<Dim, Real>(mfv::test::random_polynomial<Dim, Real>(2, rng, centre));
  mfv::sample_field(set, "u", u, false);
  mfv::sample_field(set, "v", v, false);
  Real big = 0;
  for (std::size_t j = 0; j < set.size(); ++j) big = std::max({big, std::fabs(set.field("u")[j]), std::fabs(set.field("v")[j])});
  const auto d = [](int c, int p) { return mfv::axis_index<Dim>(c, p); };
  struct Case {
    std::string scheme;
    mfv::Operator op;
    std::vector<std::string> fields;
    int order;
  };
  for (const Case& c : {Case{"rsph2", mfv::Operator::divergence, {"u", "v"}, 1}, Case{"rsph2", mfv::Operator::curl, {"u", "v"}, 1},
                        Case{"rsph2", mfv::Operator::laplacian, {"u"}, 2}, Case{"fatehi-manzari", mfv::Operator::laplacian, {"u"}, 2}}) {
    const auto scheme = mfv::make_operator_scheme<Dim, Real>(c.scheme, c.op);
    const auto columns = mfv::operator_columns<Dim>(c.scheme, scheme->outputs(), c.op);
    BOOST_TEST_REQUIRE(columns.size() == 1u);
    const auto ev = mfv::evaluate_operator(*scheme, columns, set, nb, kernel, h, c.fields, mfv::EvaluationRequest{},
                                           mfv::default_cond_max<Real>());
    std::size_t checked = 0;
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      if (ev.diagnostics[t].status != mfv::SolveStatus::ok) continue;
      const auto& x = set.positions[ev.targets[t]];
      const Real exact = c.op == mfv::Operator::divergence ? u.derivative(d(0, 1), x, 0) + v.derivative(d(1, 1), x, 0)
                         : c.op == mfv::Operator::curl     ? v.derivative(d(0, 1), x, 0) - u.derivative(d(1, 1), x, 0)
                                                           : u.derivative(d(0, 2), x, 0) + u.derivative(d(1, 2), x, 0);
      const Real allowed = 64 * ev.diagnostics[t].cond * kEps * big / std::pow(h, c.order);
      BOOST_TEST_CONTEXT(c.scheme << " " << mfv::to_string(c.op) << " particle " << ev.targets[t] << ": " << ev.value(t, 0)
                                  << " exact " << exact)
      BOOST_TEST(std::fabs(ev.value(t, 0) - exact) <= allowed);
      ++checked;
    }
    BOOST_TEST(checked * 10 >= ev.targets.size() * 9);
  }
  const auto cspm = mfv::make_scheme<Dim, Real>("cspm");
  BOOST_CHECK_THROW(mfv::operator_columns<Dim>("cspm", cspm->outputs(), mfv::Operator::laplacian), mfv::UnsupportedError);
  const auto div = mfv::operator_columns<Dim>("cspm", cspm->outputs(), mfv::Operator::divergence);
  BOOST_CHECK_THROW(mfv::evaluate_operator(*cspm, div, set, nb, kernel, h, {"u"}, mfv::EvaluationRequest{}, mfv::default_cond_max<Real>()),
                    mfv::InputError);
  BOOST_CHECK_THROW(mfv::operator_columns<1>("cspm", mfv::make_scheme<1, Real>("cspm")->outputs(), mfv::Operator::curl),
                    mfv::UnsupportedError);
}
