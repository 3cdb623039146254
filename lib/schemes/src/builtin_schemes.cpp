#include "mfv/core/error.hpp"
#include "mfv/schemes/scheme.hpp"

#include "pair_schemes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mfv {

namespace {

template <int Dim>
std::vector<Output<Dim>> value_and_gradient() {
  return derivative_outputs<Dim>(taylor_basis<Dim>(1));
}

/// Combines the outcome of one system into the particle's diagnostics: the worst status wins,
/// cond is the largest over the systems (+inf for a singular one), n_unknowns / n_used describe
/// the system that decided the status (the larger one on a tie).
template <int Dim, typename Scalar>
void record(const MomentSystem<Dim, Scalar>& system, Diagnostics<Scalar>& d) {
  const SolveStatus s = system.singular() ? SolveStatus::singular : SolveStatus::ok;
  if (d.n_unknowns == 0 || s > d.status || (s == d.status && system.n_unknowns() > d.n_unknowns)) {
    d.n_unknowns = system.n_unknowns();
    d.n_used = system.n_used();
  }
  d.status = std::max(d.status, s);
  d.cond = std::max(d.cond, system.cond());
}

/// The Shepard system (the 1 x 1 moment system sum V W) of a stencil over a subset.
template <int Dim, typename Scalar>
MomentSystem<Dim, Scalar> shepard_system(const Stencil<Dim, Scalar>& st, Subset subset) {
  static const std::vector<int> tests{0};
  static const std::vector<MultiIndex<Dim>> basis{MultiIndex<Dim>{}};
  return MomentSystem<Dim, Scalar>(st, subset, tests, basis);
}

/// Shepard value of values g (on the stencil) from its system: sum V W g / sum V W.
template <int Dim, typename Scalar>
Scalar shepard_value(const MomentSystem<Dim, Scalar>& system, std::span<const Scalar> g, Diagnostics<Scalar>& d) {
  record(system, d);
  if (system.singular()) return std::numeric_limits<Scalar>::quiet_NaN();
  return system.solve(g)[0];
}

/// CSPM gradient of values g (already differenced: g_k = f_j - f_i or a substitute) from its
/// system: solves B grad = sum V (g) dW.
template <int Dim, typename Scalar>
void cspm_gradient(const MomentSystem<Dim, Scalar>& system, Scalar h, std::span<const Scalar> g, std::span<Scalar> out,
                   Diagnostics<Scalar>& d) {
  record(system, d);
  if (system.singular()) return;
  const auto y = system.solve(g);
  for (int a = 0; a < Dim; ++a) out[static_cast<std::size_t>(a)] = y[a] / h;
}

/// Weights of the Shepard value over a subset into output row c.
template <int Dim, typename Scalar>
void shepard_weights(const Stencil<Dim, Scalar>& st, Subset subset, Weights<Dim, Scalar>& w, std::size_t c,
                     Diagnostics<Scalar>& d) {
  const auto system = shepard_system(st, subset);
  record(system, d);
  if (system.singular()) return;
  const auto phi = system.weights();
  for (std::size_t k = 0; k < st.size(); ++k) w.at(c, k) = phi(0, static_cast<Eigen::Index>(k));
}

/// Weights of the CSPM gradient system over a subset, in physical units (divided by h), into
/// output rows 1..Dim, before the f_i subtraction (callers add it).
template <int Dim, typename Scalar>
bool cspm_gradient_weights(const Stencil<Dim, Scalar>& st, Subset subset, Weights<Dim, Scalar>& w,
                           Diagnostics<Scalar>& d) {
  const auto system = gradient_system(st, subset);
  record(system, d);
  if (system.singular()) return false;
  const auto g = system.weights();
  for (int a = 0; a < Dim; ++a)
    for (std::size_t k = 0; k < st.size(); ++k) w.at(1 + static_cast<std::size_t>(a), k) = g(a, static_cast<Eigen::Index>(k)) / st.h;
  return true;
}

/// Turns weights on (f_j) into weights on (f_j - f_i) for the gradient rows, restricted to the
/// entries with use[k]: the self entry takes minus their sum.
template <int Dim, typename Scalar>
void difference_form(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w, bool same_side_only) {
  for (std::size_t c = 1; c <= static_cast<std::size_t>(Dim); ++c) {
    Scalar sum = 0;
    for (std::size_t k = 0; k < st.size(); ++k)
      if (!same_side_only || st.same_side[k]) sum += w.at(c, k);
    w.at(c, st.self) -= sum;
  }
}

template <int Dim, typename Scalar>
std::vector<Scalar> field_on_stencil(const SchemeInput<Dim, Scalar>& in) {
  std::vector<Scalar> g(in.stencil.size());
  for (std::size_t k = 0; k < g.size(); ++k) g[k] = in.field[in.stencil.j[k]];
  return g;
}

/// A scheme whose evaluate() solves moment systems that depend on the stencil only: evaluate()
/// and evaluate_fields() build them once (build()) and apply them to each field (apply(), with
/// the field's values on the stencil), so that the two give the same bits.
template <int Dim, typename Scalar, typename Systems>
class SystemScheme : public Scheme<Dim, Scalar> {
 public:
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const final {
    const Systems systems = build(in.stencil);
    return apply(systems, in.stencil, field_on_stencil(in), in.prior_gradient, out);
  }
  void evaluate_fields(const Stencil<Dim, Scalar>& st, std::size_t n_fields, std::span<const Scalar> values,
                       std::span<const Vec<Dim, Scalar>> priors, std::span<Scalar> out,
                       std::span<Diagnostics<Scalar>> diag) const final {
    this->check_fields_sizes(st, n_fields, values, priors, out, diag);
    const Systems systems = build(st);
    const std::size_t m = st.size(), n_out = this->outputs().size();
    for (std::size_t f = 0; f < n_fields; ++f) {
      std::vector<Scalar> g(values.begin() + static_cast<std::ptrdiff_t>(f * m),
                            values.begin() + static_cast<std::ptrdiff_t>((f + 1) * m));
      std::optional<Vec<Dim, Scalar>> prior;
      if (this->needs_prior_gradient()) prior = priors[f];
      diag[f] = apply(systems, st, std::move(g), prior, out.subspan(f * n_out, n_out));
    }
  }

 protected:
  virtual Systems build(const Stencil<Dim, Scalar>& st) const = 0;
  /// The outputs for the field's values g on the stencil (and the prior gradient, if needed).
  virtual Diagnostics<Scalar> apply(const Systems& systems, const Stencil<Dim, Scalar>& st, std::vector<Scalar> g,
                                    const std::optional<Vec<Dim, Scalar>>& prior, std::span<Scalar> out) const = 0;
};

/// The Shepard and gradient systems of a stencil over one subset (built in that order).
template <int Dim, typename Scalar>
struct ShepardAndGradient {
  MomentSystem<Dim, Scalar> shepard, gradient;
  ShepardAndGradient(const Stencil<Dim, Scalar>& st, Subset subset)
      : shepard(shepard_system(st, subset)), gradient(gradient_system(st, subset)) {}
};

/// shepard value and cspm gradient of the values g on the stencil from their systems (cspm, and
/// dsph-fixed on S(i)).
template <int Dim, typename Scalar>
Diagnostics<Scalar> shepard_and_cspm(const ShepardAndGradient<Dim, Scalar>& sys, const Stencil<Dim, Scalar>& st,
                                     std::vector<Scalar> g, std::span<Scalar> out) {
  Diagnostics<Scalar> d;
  out[0] = shepard_value(sys.shepard, std::span<const Scalar>(g), d);
  const Scalar fi = g[st.self];
  for (auto& v : g) v -= fi;
  cspm_gradient(sys.gradient, st.h, std::span<const Scalar>(g), out.subspan(1), d);
  return d;
}
template <int Dim, typename Scalar>
struct ShepardOnly {
  MomentSystem<Dim, Scalar> shepard;
  explicit ShepardOnly(const Stencil<Dim, Scalar>& st) : shepard(shepard_system(st, Subset::all)) {}
};

template <int Dim, typename Scalar>
class Sph final : public Scheme<Dim, Scalar> {
 public:
  std::string name() const override { return "sph"; }
  std::vector<Output<Dim>> outputs() const override { return value_and_gradient<Dim>(); }
  int claimed_degree(const Output<Dim>& o) const override { return o.order() == 0 ? -1 : 0; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 1; }
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const override {
    const auto& st = in.stencil;
    const Scalar w_scale = st.normalisation / std::pow(st.h, Dim);
    const Scalar fi = in.field[st.i];
    Scalar value = 0;
    Scalar grad[3] = {0, 0, 0};
    for (std::size_t k = 0; k < st.size(); ++k) {
      const Scalar fj = in.field[st.j[k]];
      value += st.volume[k] * fj * st.psi(k, 0);
      // grad_i W_ij = -dW/dr_ij: the kernel table holds derivatives with respect to x_j.
      for (int a = 0; a < Dim; ++a) grad[a] -= st.volume[k] * (fj - fi) * st.psi(k, 1 + a);
    }
    out[0] = value * w_scale;
    for (int a = 0; a < Dim; ++a) out[static_cast<std::size_t>(1 + a)] = grad[a] * w_scale / st.h;
    return {};
  }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    w.reset(1 + Dim, st.size());
    const Scalar w_scale = st.normalisation / std::pow(st.h, Dim);
    for (std::size_t k = 0; k < st.size(); ++k) {
      w.at(0, k) = st.volume[k] * st.psi(k, 0) * w_scale;
      for (int a = 0; a < Dim; ++a) w.at(1 + static_cast<std::size_t>(a), k) = -st.volume[k] * st.psi(k, 1 + a) * w_scale / st.h;
    }
    difference_form(st, w, false);
    return {};
  }
};

template <int Dim, typename Scalar>
class Shepard final : public SystemScheme<Dim, Scalar, ShepardOnly<Dim, Scalar>> {
  using Systems = ShepardOnly<Dim, Scalar>;

 public:
  std::string name() const override { return "shepard"; }
  std::vector<Output<Dim>> outputs() const override { return {MultiIndex<Dim>{}}; }
  int claimed_degree(const Output<Dim>&) const override { return 0; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 0; }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    Diagnostics<Scalar> d;
    w.reset(1, st.size());
    shepard_weights(st, Subset::all, w, 0, d);
    return d;
  }

 private:
  Systems build(const Stencil<Dim, Scalar>& st) const override { return Systems(st); }
  Diagnostics<Scalar> apply(const Systems& sys, const Stencil<Dim, Scalar>&, std::vector<Scalar> g,
                            const std::optional<Vec<Dim, Scalar>>&, std::span<Scalar> out) const override {
    Diagnostics<Scalar> d;
    out[0] = shepard_value(sys.shepard, std::span<const Scalar>(g), d);
    return d;
  }
};

template <int Dim, typename Scalar>
class Cspm final : public SystemScheme<Dim, Scalar, ShepardAndGradient<Dim, Scalar>> {
  using Systems = ShepardAndGradient<Dim, Scalar>;

 public:
  std::string name() const override { return "cspm"; }
  std::vector<Output<Dim>> outputs() const override { return value_and_gradient<Dim>(); }
  int claimed_degree(const Output<Dim>& o) const override { return o.order() == 0 ? 0 : 1; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 1; }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    Diagnostics<Scalar> d;
    w.reset(1 + Dim, st.size());
    shepard_weights(st, Subset::all, w, 0, d);
    if (cspm_gradient_weights(st, Subset::all, w, d)) difference_form(st, w, false);
    return d;
  }

 private:
  Systems build(const Stencil<Dim, Scalar>& st) const override { return Systems(st, Subset::all); }
  Diagnostics<Scalar> apply(const Systems& sys, const Stencil<Dim, Scalar>& st, std::vector<Scalar> g,
                            const std::optional<Vec<Dim, Scalar>>&, std::span<Scalar> out) const override {
    return shepard_and_cspm(sys, st, std::move(g), out);
  }
};

/// dsph with a prior gradient (Yan & Xu eq. 11, 12), or its fixed point (shepard and cspm on S).
template <int Dim, typename Scalar>
class Dsph final : public SystemScheme<Dim, Scalar, ShepardAndGradient<Dim, Scalar>> {
  using Systems = ShepardAndGradient<Dim, Scalar>;

 public:
  explicit Dsph(bool fixed_point) : fixed_(fixed_point) {}
  std::string name() const override { return fixed_ ? "dsph-fixed" : "dsph"; }
  std::vector<Output<Dim>> outputs() const override { return value_and_gradient<Dim>(); }
  int claimed_degree(const Output<Dim>& o) const override { return o.order() == 0 ? 0 : 1; }
  bool piecewise_by_side() const override { return true; }
  int kernel_order() const override { return 1; }
  bool needs_prior_gradient() const override { return !fixed_; }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    Diagnostics<Scalar> d;
    w.reset(1 + Dim, st.size());
    const Subset subset = fixed_ ? Subset::same_side : Subset::all;
    shepard_weights(st, subset, w, 0, d);
    if (!cspm_gradient_weights(st, subset, w, d)) return d;
    if (fixed_) {
      difference_form(st, w, true);
      return d;
    }
    // Value: the other side's f_j is replaced by f_i, so its weight moves to the self entry.
    for (std::size_t k = 0; k < st.size(); ++k)
      if (!st.same_side[k]) {
        w.at(0, st.self) += w.at(0, k);
        w.at(0, k) = 0;
      }
    // Gradient: other-side f_j - f_i is replaced by r_ij . g_i = h rho_k . g_i.
    for (std::size_t c = 1; c <= static_cast<std::size_t>(Dim); ++c)
      for (std::size_t k = 0; k < st.size(); ++k)
        if (!st.same_side[k]) {
          for (int b = 0; b < Dim; ++b) w.prior[c * Dim + static_cast<std::size_t>(b)] += w.at(c, k) * st.h * st.rho[k][b];
          w.at(c, k) = 0;
        }
    difference_form(st, w, true);
    return d;
  }

 private:
  Systems build(const Stencil<Dim, Scalar>& st) const override {
    return Systems(st, fixed_ ? Subset::same_side : Subset::all);
  }
  Diagnostics<Scalar> apply(const Systems& sys, const Stencil<Dim, Scalar>& st, std::vector<Scalar> g,
                            const std::optional<Vec<Dim, Scalar>>& prior_gradient, std::span<Scalar> out) const override {
    if (fixed_) return shepard_and_cspm(sys, st, std::move(g), out);
    Diagnostics<Scalar> d;
    const Scalar fi = g[st.self];
    // Value, eq. 11: other-side f_j replaced by f_i (the same-side entries keep f_j).
    for (std::size_t k = 0; k < g.size(); ++k)
      if (!st.same_side[k]) g[k] = fi;
    out[0] = shepard_value(sys.shepard, std::span<const Scalar>(g), d);
    // Gradient, eq. 12: other-side f_j - f_i replaced by r_ij . g_i.
    const Vec<Dim, Scalar>& prior = *prior_gradient;
    for (std::size_t k = 0; k < g.size(); ++k) g[k] = st.same_side[k] ? g[k] - fi : st.h * st.rho[k].dot(prior);
    cspm_gradient(sys.gradient, st.h, std::span<const Scalar>(g), out.subspan(1), d);
    return d;
  }

  bool fixed_;
};

/// rsph-k (subset N) and rdsph-k (subset S): square moment system of order k.
template <int Dim, typename Scalar>
class MomentMatching final : public SystemScheme<Dim, Scalar, MomentSystem<Dim, Scalar>> {
 public:
  MomentMatching(int order, Subset subset) : order_(order), subset_(subset), basis_(taylor_basis<Dim>(order)) {
    for (std::size_t t = 0; t < basis_.size(); ++t) tests_.push_back(static_cast<int>(t));
  }
  std::string name() const override {
    return (subset_ == Subset::all ? "rsph" : "rdsph") + std::to_string(order_);
  }
  std::vector<Output<Dim>> outputs() const override { return derivative_outputs<Dim>(basis_); }
  int claimed_degree(const Output<Dim>&) const override { return order_; }
  bool piecewise_by_side() const override { return subset_ == Subset::same_side; }
  int kernel_order() const override { return order_; }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    Diagnostics<Scalar> d;
    w.reset(basis_.size(), st.size());
    const MomentSystem<Dim, Scalar> system(st, subset_, tests_, basis_);
    record(system, d);
    if (system.singular()) return d;
    const auto phi = system.weights();
    for (std::size_t a = 0; a < basis_.size(); ++a) {
      const Scalar unscale = std::pow(st.h, degree<Dim>(basis_[a]));
      for (std::size_t k = 0; k < st.size(); ++k)
        w.at(a, k) = phi(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(k)) / unscale;
    }
    return d;
  }

 private:
  MomentSystem<Dim, Scalar> build(const Stencil<Dim, Scalar>& st) const override {
    return MomentSystem<Dim, Scalar>(st, subset_, tests_, basis_);
  }
  Diagnostics<Scalar> apply(const MomentSystem<Dim, Scalar>& system, const Stencil<Dim, Scalar>& st, std::vector<Scalar> g,
                            const std::optional<Vec<Dim, Scalar>>&, std::span<Scalar> out) const override {
    Diagnostics<Scalar> d;
    record(system, d);
    if (system.singular()) return d;
    const auto y = system.solve(std::span<const Scalar>(g));
    for (std::size_t a = 0; a < basis_.size(); ++a)
      out[a] = y[static_cast<Eigen::Index>(a)] / std::pow(st.h, degree<Dim>(basis_[a]));
    return d;
  }

  int order_;
  Subset subset_;
  std::vector<MultiIndex<Dim>> basis_;
  std::vector<int> tests_;
};

}  // namespace

std::vector<std::string> scheme_names() {
  std::vector<std::string> names{"sph", "shepard", "cspm", "dsph", "dsph-fixed", "rsph1", "rsph2", "rsph3",
                                 "rdsph1", "rdsph2", "rdsph3"};
  for (auto& n : pair_scheme_names()) names.push_back(std::move(n));
  return names;
}

template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_scheme(std::string_view name) {
  if (name == "sph") return std::make_unique<Sph<Dim, Scalar>>();
  if (name == "shepard") return std::make_unique<Shepard<Dim, Scalar>>();
  if (name == "cspm") return std::make_unique<Cspm<Dim, Scalar>>();
  if (name == "dsph") return std::make_unique<Dsph<Dim, Scalar>>(false);
  if (name == "dsph-fixed") return std::make_unique<Dsph<Dim, Scalar>>(true);
  if (auto pair = make_pair_scheme<Dim, Scalar>(name)) return pair;
  for (int k = 1; k <= max_kernel_derivative_order; ++k) {
    if (name == "rsph" + std::to_string(k)) return std::make_unique<MomentMatching<Dim, Scalar>>(k, Subset::all);
    if (name == "rdsph" + std::to_string(k))
      return std::make_unique<MomentMatching<Dim, Scalar>>(k, Subset::same_side);
  }
  std::string known;
  for (const auto& n : scheme_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown scheme '" + std::string(name) + "' (known: " + known + ")");
}

template <int Dim, typename Scalar>
std::vector<std::unique_ptr<Scheme<Dim, Scalar>>> lower_order_chain(const std::string& scheme) {
  std::vector<std::unique_ptr<Scheme<Dim, Scalar>>> chain;
  for (const std::string family : {"rdsph", "rsph"}) {
    if (scheme.size() != family.size() + 1 || scheme.compare(0, family.size(), family) != 0) continue;
    const int k = scheme.back() - '0';
    if (k < 2 || k > max_kernel_derivative_order) break;
    for (int j = k - 1; j >= 1; --j) chain.push_back(make_scheme<Dim, Scalar>(family + std::to_string(j)));
    return chain;
  }
  throw InputError("lower-order fallback: scheme '" + scheme +
                   "' has none (rsph2, rsph3, rdsph2 and rdsph3 fall back to the same family one order lower, down to order 1)");
}

void check_kernel_supports(const Kernel& kernel, int kernel_order, const std::string& scheme) {
  if (kernel.smoothness() >= kernel_order) return;
  throw UnsupportedError("scheme " + scheme + " uses kernel derivatives of order " +
                         std::to_string(kernel_order) + " as test functions, but kernel " + kernel.name() +
                         " is only C" + std::to_string(kernel.smoothness()) +
                         " (its derivatives of order " + std::to_string(kernel.smoothness() + 1) +
                         " jump); use quintic or wendland-c4");
}

template <typename Scalar>
SolveStatus classify(bool singular, Scalar cond, Scalar cond_max) {
  if (singular || !std::isfinite(cond)) return SolveStatus::singular;
  return cond > cond_max ? SolveStatus::ill_conditioned : SolveStatus::ok;
}

template <typename Scalar>
Scalar default_cond_max() {
  return Scalar(1) / std::sqrt(std::numeric_limits<Scalar>::epsilon());
}

template std::unique_ptr<Scheme<1, double>> make_scheme<1, double>(std::string_view);
template std::unique_ptr<Scheme<2, double>> make_scheme<2, double>(std::string_view);
template std::unique_ptr<Scheme<3, double>> make_scheme<3, double>(std::string_view);
template std::unique_ptr<Scheme<1, long double>> make_scheme<1, long double>(std::string_view);
template std::unique_ptr<Scheme<2, long double>> make_scheme<2, long double>(std::string_view);
template std::unique_ptr<Scheme<3, long double>> make_scheme<3, long double>(std::string_view);
template std::vector<std::unique_ptr<Scheme<1, double>>> lower_order_chain<1, double>(const std::string&);
template std::vector<std::unique_ptr<Scheme<2, double>>> lower_order_chain<2, double>(const std::string&);
template std::vector<std::unique_ptr<Scheme<3, double>>> lower_order_chain<3, double>(const std::string&);
template std::vector<std::unique_ptr<Scheme<1, long double>>> lower_order_chain<1, long double>(const std::string&);
template std::vector<std::unique_ptr<Scheme<2, long double>>> lower_order_chain<2, long double>(const std::string&);
template std::vector<std::unique_ptr<Scheme<3, long double>>> lower_order_chain<3, long double>(const std::string&);
template SolveStatus classify<double>(bool, double, double);
template SolveStatus classify<long double>(bool, long double, long double);
template double default_cond_max<double>();
template long double default_cond_max<long double>();

}  // namespace mfv
