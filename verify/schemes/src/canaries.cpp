#include "mfv/verify/schemes/canaries.hpp"

#include <cmath>

namespace mfv::verify {

namespace {

/// evaluate() of a scheme defined by its weights: sum_k phi_k f_k per output.
template <int Dim, typename Scalar>
Diagnostics<Scalar> evaluate_by_weights(const Scheme<Dim, Scalar>& scheme, const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) {
  Weights<Dim, Scalar> w;
  const auto d = scheme.weights(in.stencil, w);
  for (std::size_t c = 0; c < w.n_outputs; ++c) {
    Scalar s = 0;
    for (std::size_t k = 0; k < w.n_stencil; ++k) s += w.at(c, k) * in.field[in.stencil.j[k]];
    out[c] = s;
  }
  return d;
}

/// Delegates to a built-in scheme, changing its name, its claims or its results.
template <int Dim, typename Scalar>
class Wrapped : public Scheme<Dim, Scalar> {
 public:
  Wrapped(std::string name, std::unique_ptr<Scheme<Dim, Scalar>> inner) : name_(std::move(name)), inner_(std::move(inner)) {}
  std::string name() const override { return name_; }
  std::vector<Output<Dim>> outputs() const override { return inner_->outputs(); }
  int claimed_degree(const Output<Dim>& a) const override { return inner_->claimed_degree(a); }
  bool piecewise_by_side() const override { return inner_->piecewise_by_side(); }
  int kernel_order() const override { return inner_->kernel_order(); }
  bool needs_prior_gradient() const override { return inner_->needs_prior_gradient(); }
  bool conservative() const override { return inner_->conservative(); }
  std::string adjoint_divergence() const override { return inner_->adjoint_divergence(); }
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const override {
    const auto d = inner_->evaluate(in, out);
    mutate(out);
    return d;
  }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    const auto d = inner_->weights(st, w);
    std::vector<Scalar> column(w.n_outputs);
    for (std::size_t k = 0; k < w.n_stencil; ++k) {
      for (std::size_t c = 0; c < w.n_outputs; ++c) column[c] = w.at(c, k);
      mutate(column);
      for (std::size_t c = 0; c < w.n_outputs; ++c) w.at(c, k) = column[c];
    }
    return d;
  }

 protected:
  /// Applied to the outputs (linear, so it may be applied to weight columns too).
  virtual void mutate(std::span<Scalar>) const {}
  std::string name_;
  std::unique_ptr<Scheme<Dim, Scalar>> inner_;
};

template <int Dim, typename Scalar>
class AllNeighbours final : public Wrapped<Dim, Scalar> {
 public:
  AllNeighbours() : Wrapped<Dim, Scalar>("rdsph2-all-neighbours", make_scheme<Dim, Scalar>("rsph2")) {}
  bool piecewise_by_side() const override { return true; }
};

template <int Dim, typename Scalar>
class SignFlip final : public Wrapped<Dim, Scalar> {
 public:
  SignFlip() : Wrapped<Dim, Scalar>("cspm-sign-flip", make_scheme<Dim, Scalar>("cspm")) {}

 protected:
  void mutate(std::span<Scalar> out) const override {
    for (std::size_t c = 1; c < out.size(); ++c) out[c] = -out[c];
  }
};

/// sph-sym with the particle's own volume in place of its neighbour's, G_i = sum_j V_i (f_i +
/// f_j) grad_i W_ij (the slip m_i / rho_i for m_j / rho_j): still a pair sum, no longer
/// antisymmetric where volumes differ, so sum_i V_i G_i != 0. It claims what sph-sym claims.
template <int Dim, typename Scalar>
class OwnVolume final : public Wrapped<Dim, Scalar> {
 public:
  OwnVolume() : Wrapped<Dim, Scalar>("sph-sym-own-volume", make_scheme<Dim, Scalar>("sph-sym")) {}
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const override {
    return evaluate_by_weights(*this, in, out);
  }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    const auto d = this->inner_->weights(st, w);
    const Scalar own = st.volume[st.self];
    for (std::size_t c = 0; c < w.n_outputs; ++c) {
      Scalar self = 0;
      for (std::size_t k = 0; k < w.n_stencil; ++k)
        if (k != st.self) {
          w.at(c, k) *= own / st.volume[k];
          self += w.at(c, k);
        }
      w.at(c, st.self) = self;
    }
    return d;
  }
};

/// cspm whose gradient sum takes each neighbour's kernel normalised at the particle's own h where
/// the pair kernel has h_j: weight k of the gradient times (h_j / h_i)^(Dim + 1), the self entry
/// rebalanced (constants stay exact), the correction matrix as cspm's. The slip of a variable-h
/// code that corrects with one kernel and sums with another: invisible with one h, and with
/// per-particle h no longer exact for linear fields. It claims what cspm claims.
template <int Dim, typename Scalar>
class HSlip final : public Wrapped<Dim, Scalar> {
 public:
  HSlip() : Wrapped<Dim, Scalar>("cspm-h-slip", make_scheme<Dim, Scalar>("cspm")) {}
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const override {
    return evaluate_by_weights(*this, in, out);
  }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    const auto d = this->inner_->weights(st, w);
    if (!st.per_particle) return d;
    for (std::size_t c = 1; c < w.n_outputs; ++c) {
      Scalar self = 0;
      for (std::size_t k = 0; k < w.n_stencil; ++k)
        if (k != st.self) {
          w.at(c, k) *= std::pow(st.h_j[k] / st.h, Dim + 1);
          self -= w.at(c, k);
        }
      w.at(c, st.self) = self;
    }
    return d;
  }
};

/// rsph2 with the d_xy term missing from the basis: tests and unknowns lose the mixed index.
template <int Dim, typename Scalar>
class NoCrossTerm final : public Scheme<Dim, Scalar> {
 public:
  NoCrossTerm() {
    for (const auto& a : taylor_basis<Dim>(2)) {
      const bool cross = Dim > 1 && a[0] == 1 && a[1] == 1;
      if (!cross) kept_.push_back(a);
      tests_all_.push_back(canonical_position<Dim>(a));
    }
    for (const auto& a : kept_) tests_.push_back(canonical_position<Dim>(a));
  }
  std::string name() const override { return "rsph2-no-cross-term"; }
  std::vector<Output<Dim>> outputs() const override { return derivative_outputs<Dim>(taylor_basis<Dim>(2)); }
  int claimed_degree(const Output<Dim>&) const override { return 2; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 2; }
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const override {
    return evaluate_by_weights(*this, in, out);
  }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const override {
    Diagnostics<Scalar> d;
    w.reset(tests_all_.size(), st.size());
    const MomentSystem<Dim, Scalar> system(st, Subset::all, tests_, kept_);
    d.cond = system.cond();
    d.n_unknowns = system.n_unknowns();
    d.n_used = system.n_used();
    if (system.singular()) {
      d.status = SolveStatus::singular;
      return d;
    }
    const auto phi = system.weights();
    for (std::size_t a = 0; a < kept_.size(); ++a) {
      const auto c = static_cast<std::size_t>(canonical_position<Dim>(kept_[a]));
      const Scalar unscale = std::pow(st.h, degree<Dim>(kept_[a]));
      for (std::size_t k = 0; k < st.size(); ++k) w.at(c, k) = phi(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(k)) / unscale;
    }
    return d;
  }

 private:
  std::vector<MultiIndex<Dim>> kept_;
  std::vector<int> tests_, tests_all_;
};

}  // namespace

std::vector<std::string> canary_names() {
  return {"rdsph2-all-neighbours", "cspm-sign-flip", "rsph2-no-cross-term", "sph-sym-own-volume", "cspm-h-slip"};
}

template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_canary(const std::string& name) {
  if (name == "rdsph2-all-neighbours") return std::make_unique<AllNeighbours<Dim, Scalar>>();
  if (name == "cspm-sign-flip") return std::make_unique<SignFlip<Dim, Scalar>>();
  if (name == "rsph2-no-cross-term") return std::make_unique<NoCrossTerm<Dim, Scalar>>();
  if (name == "sph-sym-own-volume") return std::make_unique<OwnVolume<Dim, Scalar>>();
  if (name == "cspm-h-slip") return std::make_unique<HSlip<Dim, Scalar>>();
  return nullptr;
}

template std::unique_ptr<Scheme<1, Real>> make_canary<1, Real>(const std::string&);
template std::unique_ptr<Scheme<2, Real>> make_canary<2, Real>(const std::string&);
template std::unique_ptr<Scheme<3, Real>> make_canary<3, Real>(const std::string&);

}  // namespace mfv::verify
