// The pair-form operators solvers run (docs/mathematics.md, "Operators"): the conservative
// gradient sph-sym, the Laplacians of Brookshaw, Morris and plain SPH, and the corrected
// Laplacian of Fatehi & Manzari. Each is a sum over the pairs (i, j), j != i, of a coefficient
// times f_j - f_i (f_i + f_j for sph-sym), evaluated in that form: a constant field gives an
// exact zero, as in a solver.
//
// Notation as in the formulas: x_ij = x_i - x_j = -h rho_k, r = |x_ij|, grad_i W_ij = -grad_j W
// = -normalisation / h^(Dim + 1) * (psi(k, 1 + a))_a (the stencil's table is with respect to x_j).
#include "pair_schemes.hpp"

#include "mfv/core/error.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace mfv {

namespace {

template <int Dim, typename Scalar>
Vec<Dim, Scalar> scaled_gradient(const Stencil<Dim, Scalar>& st, std::size_t k) {
  Vec<Dim, Scalar> g;
  for (int a = 0; a < Dim; ++a) g[a] = st.psi(k, 1 + a);
  return g;
}

/// A pair form: output o = sum_{k != self} d[o][k] (f_k + sign f_i), sign -1 (a difference
/// form: constants give exactly zero) or +1 (sph-sym's sum form); coefficients() gives d. The
/// weights are d, with sign * sum_k d[o][k] on the self entry.
template <int Dim, typename Scalar>
class PairScheme : public Scheme<Dim, Scalar> {
 public:
  explicit PairScheme(std::vector<Output<Dim>> outputs) : outputs_(std::move(outputs)) {}
  std::vector<Output<Dim>> outputs() const final { return outputs_; }
  Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const final {
    const auto& st = in.stencil;
    const std::size_t n_out = outputs_.size(), m = st.size();
    std::vector<Scalar> d(n_out * m, Scalar(0));
    const Diagnostics<Scalar> diag = conditioned(st, d);
    const Scalar fi = in.field[st.i];
    for (std::size_t o = 0; o < n_out; ++o) {
      Scalar s = 0;
      for (std::size_t k = 0; k < m; ++k)
        if (k != st.self) s += d[o * m + k] * (in.field[st.j[k]] + sign() * fi);
      out[o] = diag.status == SolveStatus::ok ? s : std::numeric_limits<Scalar>::quiet_NaN();
    }
    return diag;
  }
  Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) const final {
    const std::size_t n_out = outputs_.size(), m = st.size();
    w.reset(n_out, m);
    std::vector<Scalar> d(n_out * m, Scalar(0));
    const Diagnostics<Scalar> diag = conditioned(st, d);
    for (std::size_t o = 0; o < n_out; ++o) {
      Scalar self = 0;
      for (std::size_t k = 0; k < m; ++k)
        if (k != st.self) {
          w.at(o, k) = d[o * m + k];
          self += d[o * m + k];
        }
      w.at(o, st.self) = sign() * self;
    }
    return diag;
  }

 protected:
  /// coefficients(), and cond at least the weights' amplification h^|a| sum_k |w_k| (the
  /// factor by which a pair sum scales the round-off of max |f| / h^|a|; a pair form solves
  /// nothing else, a corrected one also reports its systems).
  Diagnostics<Scalar> conditioned(const Stencil<Dim, Scalar>& st, std::vector<Scalar>& d) const {
    Diagnostics<Scalar> diag = coefficients(st, d);
    if (diag.status != SolveStatus::ok) return diag;
    const std::size_t m = st.size();
    for (std::size_t o = 0; o < outputs_.size(); ++o) {
      Scalar norm = 0;
      for (std::size_t k = 0; k < m; ++k)
        if (k != st.self) norm += 2 * std::fabs(d[o * m + k]);
      diag.cond = std::max(diag.cond, norm * std::pow(st.h, outputs_[o].order()));
    }
    return diag;
  }
  virtual Scalar sign() const { return -1; }
  /// d[o * m + k] for the stencil's m entries (the self entry is ignored).
  virtual Diagnostics<Scalar> coefficients(const Stencil<Dim, Scalar>& st, std::vector<Scalar>& d) const = 0;

 private:
  std::vector<Output<Dim>> outputs_;
};

/// Brookshaw (1985): L_i = 2 sum_{j != i} V_j (f_i - f_j) (x_ij . grad_i W_ij) / r^2; Morris,
/// Fox & Zhu (1997): r^2 + eta^2 in the denominator, eta = 0.1 h.
template <int Dim, typename Scalar>
class Brookshaw final : public PairScheme<Dim, Scalar> {
 public:
  explicit Brookshaw(bool morris) : PairScheme<Dim, Scalar>({laplacian_output<Dim>()}), morris_(morris) {}
  std::string name() const override { return morris_ ? "morris" : "brookshaw"; }
  int claimed_degree(const Output<Dim>&) const override { return 0; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 1; }

 protected:
  Diagnostics<Scalar> coefficients(const Stencil<Dim, Scalar>& st, std::vector<Scalar>& d) const override {
    // x_ij . grad_i W_ij / r^2 = normalisation / h^(Dim + 2) * (rho . psi_grad) / |rho|^2, and
    // f_i - f_j = -(f_j - f_i).
    const Scalar scale = -2 * st.normalisation / std::pow(st.h, Dim + 2);
    const Scalar eta2 = morris_ ? Scalar(1) / 100 : Scalar(0);
    for (std::size_t k = 0; k < st.size(); ++k)
      if (k != st.self)
        d[k] = scale * st.volume[k] * st.rho[k].dot(scaled_gradient(st, k)) / (st.rho[k].squaredNorm() + eta2);
    return {};
  }

 private:
  bool morris_;
};

/// The SPH Laplacian: L_i = sum_j V_j (f_j - f_i) lap W_ij.
template <int Dim, typename Scalar>
class SphLaplacian final : public PairScheme<Dim, Scalar> {
 public:
  SphLaplacian() : PairScheme<Dim, Scalar>({laplacian_output<Dim>()}) {}
  std::string name() const override { return "sph"; }
  int claimed_degree(const Output<Dim>&) const override { return 0; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 2; }

 protected:
  Diagnostics<Scalar> coefficients(const Stencil<Dim, Scalar>& st, std::vector<Scalar>& d) const override {
    const Scalar scale = st.normalisation / std::pow(st.h, Dim + 2);
    int pure[3] = {0, 0, 0};
    for (int c = 0; c < Dim; ++c) pure[c] = canonical_position<Dim>(axis_index<Dim>(c, 2));
    for (std::size_t k = 0; k < st.size(); ++k) {
      if (k == st.self) continue;
      Scalar lap = 0;
      for (int c = 0; c < Dim; ++c) lap += st.psi(k, pure[c]);
      d[k] = scale * st.volume[k] * lap;
    }
    return {};
  }
};

/// The conservative pair gradient: G_i = sum_{j != i} V_j (f_i + f_j) grad_i W_ij.
template <int Dim, typename Scalar>
class SphSym final : public PairScheme<Dim, Scalar> {
 public:
  SphSym() : PairScheme<Dim, Scalar>(derivative_outputs<Dim>(first_derivatives<Dim>())) {}
  std::string name() const override { return "sph-sym"; }
  int claimed_degree(const Output<Dim>&) const override { return -1; }
  bool conservative() const override { return true; }
  std::string adjoint_divergence() const override { return "sph"; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 1; }

 protected:
  Scalar sign() const override { return 1; }
  Diagnostics<Scalar> coefficients(const Stencil<Dim, Scalar>& st, std::vector<Scalar>& d) const override {
    const Scalar scale = st.normalisation / std::pow(st.h, Dim + 1);
    const std::size_t m = st.size();
    for (int a = 0; a < Dim; ++a)
      for (std::size_t k = 0; k < m; ++k)
        if (k != st.self) d[static_cast<std::size_t>(a) * m + k] = -scale * st.volume[k] * st.psi(k, 1 + a);  // V_j (grad_i W_ij)_a
    return {};
  }
};

/// Fatehi & Manzari (2011), the corrected Laplacian:
///   L_i = Bhat_i : sum_{j != i} 2 V_j e_ij (x) grad_i W_ij [ (f_i - f_j) / r - e_ij . g_i ],
/// e_ij = x_ij / r, g_i the renormalised (CSPM) gradient and Bhat_i the symmetric tensor that
/// makes it exact for quadratics. Bhat is found here from that defining property: with T(f) the
/// bracketed tensor sum, Bhat : T(m_b) = lap m_b for the d(d+1)/2 quadratic Taylor monomials m_b
/// (FM's eq. 40 is the same system written with the moment tensors A, B, C, E; the 50-digit twin
/// assembles it that way). Everything in the scaled frame rho; L = L_rho / h^2.
template <int Dim, typename Scalar>
class FatehiManzari final : public PairScheme<Dim, Scalar> {
 public:
  FatehiManzari() : PairScheme<Dim, Scalar>({laplacian_output<Dim>()}) {}
  std::string name() const override { return "fatehi-manzari"; }
  int claimed_degree(const Output<Dim>&) const override { return 2; }
  bool piecewise_by_side() const override { return false; }
  int kernel_order() const override { return 1; }

 protected:
  Diagnostics<Scalar> coefficients(const Stencil<Dim, Scalar>& st, std::vector<Scalar>& out) const override {
    constexpr int n_sym = Dim * (Dim + 1) / 2;
    using Tensor = Eigen::Matrix<Scalar, Dim, Dim>;
    using Square = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, n_sym, n_sym>;
    Diagnostics<Scalar> d;
    const std::size_t m = st.size();
    // The renormalised gradient in the scaled frame: g = Phi (f - f_i), Phi = B^-1 P.
    const MomentSystem<Dim, Scalar> gradient = gradient_system(st, Subset::all);
    d.n_unknowns = Dim;
    d.n_used = gradient.n_used();
    d.cond = gradient.cond();
    if (gradient.singular()) {
      d.status = SolveStatus::singular;
      return d;
    }
    const auto phi = gradient.weights();  // Dim x m, on f_j (the f_i term is added below)
    // Per neighbour: e = x_ij / r, gamma = grad_i W (scaled, unnormalised), 1 / r, 2 V.
    std::vector<Vec<Dim, Scalar>> e(m), gamma(m);
    std::vector<Scalar> inv_r(m, Scalar(0)), two_v(m, Scalar(0));
    for (std::size_t k = 0; k < m; ++k) {
      if (k == st.self) continue;
      const Scalar r = st.rho[k].norm();
      e[k] = -st.rho[k] / r;
      gamma[k] = -scaled_gradient(st, k);
      inv_r[k] = 1 / r;
      two_v[k] = 2 * st.volume[k];
    }
    // T(f) = sum_k 2 V_k e_k gamma_k^T [ (f_i - f_k) / r_k - e_k . g(f) ] for a field given by its
    // values on the stencil (f_i = 0 here: every test field below is centred at x_i).
    const auto bracket = [&](const std::vector<Scalar>& f) {
      Vec<Dim, Scalar> g = Vec<Dim, Scalar>::Zero();
      for (std::size_t k = 0; k < m; ++k)
        for (int a = 0; a < Dim; ++a) g[a] += phi(a, static_cast<Eigen::Index>(k)) * (f[k] - f[st.self]);
      Tensor t = Tensor::Zero();
      for (std::size_t k = 0; k < m; ++k) {
        if (k == st.self) continue;
        t += (two_v[k] * ((f[st.self] - f[k]) * inv_r[k] - e[k].dot(g))) * e[k] * gamma[k].transpose();
      }
      return t;
    };
    // The symmetric unknowns (a, c), a <= c; Bhat : T = sum Bhat_ac (T_ac + T_ca) over a < c.
    static const auto pairs = symmetric_pairs<Dim>();
    Square g = Square::Zero(n_sym, n_sym);
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, n_sym, 1> rhs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, n_sym, 1>::Zero(n_sym);
    static const auto quadratics = homogeneous_basis<Dim>(2);
    std::vector<Scalar> f(m);
    for (int q = 0; q < n_sym; ++q) {
      const auto& b = quadratics[static_cast<std::size_t>(q)];
      for (std::size_t k = 0; k < m; ++k) f[k] = taylor_monomial<Dim, Scalar>(b, st.rho[k]);
      const Tensor t = bracket(f);
      for (int u = 0; u < n_sym; ++u) g(q, u) = symmetric_contraction(t, pairs[static_cast<std::size_t>(u)]);
      rhs[q] = laplacian_at_origin<Dim, Scalar>(b);
    }
    Eigen::FullPivLU<Square> lu(g);
    d.n_unknowns = n_sym;
    if (lu.rank() < n_sym) {
      d.status = SolveStatus::singular;
      d.cond = std::numeric_limits<Scalar>::infinity();
      return d;
    }
    const Square inverse = lu.inverse();
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, n_sym, 1> bhat_sym = inverse * rhs;
    d.cond = std::max(d.cond, g.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff());
    Tensor bhat;
    for (int u = 0; u < n_sym; ++u) {
      const auto& [a, c] = pairs[static_cast<std::size_t>(u)];
      bhat(a, c) = bhat(c, a) = bhat_sym[u];
    }
    // L_rho = sum_k A_k (f_i - f_k) / r_k - (sum_k A_k e_k) . g(f), A_k = 2 V_k e_k^T Bhat gamma_k,
    // g(f) = sum_k Phi_k (f_k - f_i): L = sum_k (-A_k / r_k - c . Phi_k) (f_k - f_i) / h^2.
    const Scalar unscale = 1 / (st.h * st.h);
    Vec<Dim, Scalar> c = Vec<Dim, Scalar>::Zero();
    for (std::size_t k = 0; k < m; ++k) {
      if (k == st.self) continue;
      const Scalar a = two_v[k] * e[k].dot(bhat * gamma[k]);
      c += a * e[k];
      out[k] = -a * inv_r[k];
    }
    for (std::size_t k = 0; k < m; ++k) {
      if (k == st.self) continue;
      Scalar cp = 0;
      for (int a = 0; a < Dim; ++a) cp += c[a] * phi(a, static_cast<Eigen::Index>(k));
      out[k] = (out[k] - cp) * unscale;
    }
    return d;
  }
};

}  // namespace

std::vector<std::string> pair_scheme_names() { return {"sph-sym", "brookshaw", "morris", "fatehi-manzari"}; }

template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_pair_scheme(std::string_view name) {
  if (name == "sph-sym") return std::make_unique<SphSym<Dim, Scalar>>();
  if (name == "brookshaw") return std::make_unique<Brookshaw<Dim, Scalar>>(false);
  if (name == "morris") return std::make_unique<Brookshaw<Dim, Scalar>>(true);
  if (name == "fatehi-manzari") return std::make_unique<FatehiManzari<Dim, Scalar>>();
  return nullptr;
}

template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_sph_laplacian() {
  return std::make_unique<SphLaplacian<Dim, Scalar>>();
}

#define MFV_INSTANTIATE(D, S)                                                        \
  template std::unique_ptr<Scheme<D, S>> make_pair_scheme<D, S>(std::string_view); \
  template std::unique_ptr<Scheme<D, S>> make_sph_laplacian<D, S>();
MFV_INSTANTIATE(1, double)
MFV_INSTANTIATE(2, double)
MFV_INSTANTIATE(3, double)
MFV_INSTANTIATE(1, long double)
MFV_INSTANTIATE(2, long double)
MFV_INSTANTIATE(3, long double)
#undef MFV_INSTANTIATE

}  // namespace mfv
