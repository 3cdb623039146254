#include "mfv/schemes/moment_engine.hpp"

#include "mfv/core/blocked_product.hpp"

#include <cmath>
#include <memory>
#include <limits>

namespace mfv {

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::ok: return "ok";
    case SolveStatus::ill_conditioned: return "ill-conditioned";
    case SolveStatus::singular: return "singular";
  }
  return "?";
}

/// Per-thread pool of workspaces: a system takes one in its constructor and gives it back in
/// its destructor (both in the same thread: a system lives inside one call).
template <typename Workspace>
struct Pool {
  std::vector<std::unique_ptr<Workspace>> all;
  std::vector<Workspace*> free;
  static Pool& local() {
    thread_local Pool pool;
    return pool;
  }
};

template <int Dim, typename Scalar>
typename MomentSystem<Dim, Scalar>::Workspace* MomentSystem<Dim, Scalar>::acquire() {
  auto& pool = Pool<Workspace>::local();
  if (pool.free.empty()) {
    pool.all.push_back(std::make_unique<Workspace>());
    return pool.all.back().get();
  }
  Workspace* w = pool.free.back();
  pool.free.pop_back();
  return w;
}

template <int Dim, typename Scalar>
void MomentSystem<Dim, Scalar>::release(Workspace* w) {
  Pool<Workspace>::local().free.push_back(w);
}

template <int Dim, typename Scalar>
MomentSystem<Dim, Scalar>::~MomentSystem() {
  release(work_);
}

template <int Dim, typename Scalar>
MomentSystem<Dim, Scalar>::MomentSystem(const Stencil<Dim, Scalar>& stencil, Subset subset,
                                        std::span<const int> tests,
                                        std::span<const MultiIndex<Dim>> basis)
    : stencil_(stencil),
      work_(acquire()),
      subset_(subset),
      tests_(tests),
      basis_(basis),
      cond_(std::numeric_limits<Scalar>::infinity()) {
  const auto n = static_cast<Eigen::Index>(basis_.size());
  const auto un = static_cast<std::size_t>(n);
  auto& used = work_->used;
  used.clear();
  for (std::size_t k = 0; k < stencil.size(); ++k)
    if (subset == Subset::all || stencil.same_side[k]) used.push_back(k);
  const std::size_t nu = used.size();
  n_used_ = static_cast<int>(nu);
  m_.setZero(n, n);
  // P[t][u] = V psi_t and the monomials m_a(rho) of the used entries, then
  // M[t][a] = sum_u P[t][u] m_a(rho_u) in ascending stencil order.
  auto& p = work_->p;
  auto& mono = work_->mono;
  p.resize(un * nu);
  mono.resize(un * nu);
  // taylor_monomial(a, rho) = (product of rho's components, in order) / a!; where a! is a power
  // of two the division is the multiplication by its exact reciprocal (the same rounded value).
  Scalar divisor[max_moment_unknowns], reciprocal[max_moment_unknowns];
  bool exact[max_moment_unknowns];
  for (std::size_t a = 0; a < un; ++a) {
    const long f = factorial<Dim>(basis_[a]);
    divisor[a] = static_cast<Scalar>(f);
    exact[a] = (f & (f - 1)) == 0;
    reciprocal[a] = Scalar(1) / divisor[a];
  }
  // The product of rho's components for entry a is that of its parent (a less one power of its
  // last non-zero component, found earlier in the basis) times that component: the
  // multiplications of the loop over components, in the same order, one per entry. parent -1:
  // the constant; -2: no parent earlier in the basis, the loop itself.
  int parent[max_moment_unknowns], axis[max_moment_unknowns];
  for (std::size_t a = 0; a < un; ++a) {
    int last = -1;
    for (int c = 0; c < Dim; ++c)
      if (basis_[a][static_cast<std::size_t>(c)] > 0) last = c;
    parent[a] = last < 0 ? -1 : -2;
    axis[a] = last;
    if (last < 0) continue;
    MultiIndex<Dim> q = basis_[a];
    --q[static_cast<std::size_t>(last)];
    for (std::size_t b = 0; b < a; ++b)
      if (basis_[b] == q) {
        parent[a] = static_cast<int>(b);
        break;
      }
  }
  Scalar x[max_moment_unknowns];
  for (std::size_t u = 0; u < nu; ++u) {
    const std::size_t k = used[u];
    const auto& r = stencil.rho[k];
    const Scalar v = stencil.volume[k];
    const Scalar* psi = stencil.psi_values.data() + k * static_cast<std::size_t>(stencil.n_terms);
    for (std::size_t a = 0; a < un; ++a) {
      p[a * nu + u] = v * psi[tests_[a]];
      if (parent[a] >= 0) {
        x[a] = x[parent[a]] * r[axis[a]];
      } else {
        x[a] = 1;
        if (parent[a] == -2)
          for (int c = 0; c < Dim; ++c)
            for (int e = 0; e < basis_[a][static_cast<std::size_t>(c)]; ++e) x[a] *= r[c];
      }
      mono[a * nu + u] = exact[a] ? x[a] * reciprocal[a] : x[a] / divisor[a];
    }
  }
  blocked_product(p.data(), mono.data(), un, un, nu, [&](std::size_t t, std::size_t a, Scalar v) {
    m_(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(a)) = v;
  });
  if (n_used_ < n) {
    singular_ = true;
    return;
  }
  lu_.compute(m_);
  if (lu_.rank() < n) {
    singular_ = true;
    return;
  }
  inverse_ = lu_.inverse();
  cond_ = m_.cwiseAbs().colwise().sum().maxCoeff() * inverse_.cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(cond_)) {
    singular_ = true;
    cond_ = std::numeric_limits<Scalar>::infinity();
  }
}

template <int Dim, typename Scalar>
typename MomentSystem<Dim, Scalar>::Vector MomentSystem<Dim, Scalar>::solve(std::span<const Scalar> g) const {
  const auto n = static_cast<Eigen::Index>(basis_.size());
  const auto& used = work_->used;
  const std::size_t nu = used.size();
  Vector b = Vector::Zero(n);
  for (Eigen::Index t = 0; t < n; ++t) {
    const Scalar* pt = work_->p.data() + static_cast<std::size_t>(t) * nu;
    Scalar sum = 0;
    for (std::size_t u = 0; u < nu; ++u) sum += pt[u] * g[used[u]];
    b[t] = sum;
  }
  return lu_.solve(b);
}

template <int Dim, typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> MomentSystem<Dim, Scalar>::weights() const {
  const auto n = static_cast<Eigen::Index>(basis_.size());
  const auto m = static_cast<Eigen::Index>(stencil_.size());
  const auto& used = work_->used;
  const std::size_t nu = used.size();
  const auto un = static_cast<std::size_t>(n);
  // Phi = M^-1 P as the product of the inverse (computed for cond) with P: the same round-off
  // bound, cond eps, as the LU solve it replaces, at a fraction of its cost for these small
  // systems (where Eigen's blocked triangular solves and its long double GEMM kernel dominate
  // the cost).
  auto& inv = work_->inverse;
  auto& pt = work_->p_transposed;
  inv.resize(un * un);
  pt.resize(nu * un);
  for (std::size_t t = 0; t < un; ++t)
    for (std::size_t a = 0; a < un; ++a) inv[t * un + a] = inverse_(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(a));
  for (std::size_t t = 0; t < un; ++t)
    for (std::size_t u = 0; u < nu; ++u) pt[u * un + t] = work_->p[t * nu + u];
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> phi = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(n, m);
  blocked_product(inv.data(), pt.data(), un, nu, un, [&](std::size_t t, std::size_t u, Scalar v) {
    phi(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(used[u])) = v;
  });
  return phi;
}

template class MomentSystem<1, double>;
template class MomentSystem<2, double>;
template class MomentSystem<3, double>;
template class MomentSystem<1, long double>;
template class MomentSystem<2, long double>;
template class MomentSystem<3, long double>;

}  // namespace mfv
