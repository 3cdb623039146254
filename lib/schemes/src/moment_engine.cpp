#include "mfv/schemes/moment_engine.hpp"

#include <cmath>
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

template <int Dim, typename Scalar>
MomentSystem<Dim, Scalar>::MomentSystem(const Stencil<Dim, Scalar>& stencil, Subset subset,
                                        std::span<const int> tests,
                                        std::span<const MultiIndex<Dim>> basis)
    : stencil_(stencil),
      subset_(subset),
      tests_(tests.begin(), tests.end()),
      basis_(basis.begin(), basis.end()),
      cond_(std::numeric_limits<Scalar>::infinity()) {
  const auto n = static_cast<Eigen::Index>(basis_.size());
  m_.setZero(n, n);
  Scalar mono[max_moment_unknowns];
  for (std::size_t k = 0; k < stencil.size(); ++k) {
    if (subset == Subset::same_side && !stencil.same_side[k]) continue;
    ++n_used_;
    for (Eigen::Index a = 0; a < n; ++a)
      mono[a] = taylor_monomial<Dim, Scalar>(basis_[static_cast<std::size_t>(a)], stencil.rho[k]);
    for (Eigen::Index t = 0; t < n; ++t) {
      const Scalar pv = stencil.volume[k] * stencil.psi(k, tests_[static_cast<std::size_t>(t)]);
      if (pv == Scalar(0)) continue;
      for (Eigen::Index a = 0; a < n; ++a) m_(t, a) += pv * mono[a];
    }
  }
  if (n_used_ < n) {
    singular_ = true;
    return;
  }
  lu_.compute(m_);
  if (lu_.rank() < n) {
    singular_ = true;
    return;
  }
  const Matrix inverse = lu_.inverse();
  cond_ = m_.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(cond_)) {
    singular_ = true;
    cond_ = std::numeric_limits<Scalar>::infinity();
  }
}

template <int Dim, typename Scalar>
typename MomentSystem<Dim, Scalar>::Vector MomentSystem<Dim, Scalar>::solve(std::span<const Scalar> g) const {
  const auto n = static_cast<Eigen::Index>(basis_.size());
  Vector b = Vector::Zero(n);
  for (std::size_t k = 0; k < stencil_.size(); ++k) {
    if (subset_ == Subset::same_side && !stencil_.same_side[k]) continue;
    for (Eigen::Index t = 0; t < n; ++t)
      b[t] += stencil_.volume[k] * stencil_.psi(k, tests_[static_cast<std::size_t>(t)]) * g[k];
  }
  return lu_.solve(b);
}

template <int Dim, typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> MomentSystem<Dim, Scalar>::weights() const {
  const auto n = static_cast<Eigen::Index>(basis_.size());
  const auto m = static_cast<Eigen::Index>(stencil_.size());
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> p = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>::Zero(n, m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (subset_ == Subset::same_side && !stencil_.same_side[kk]) continue;
    for (Eigen::Index t = 0; t < n; ++t)
      p(t, k) = stencil_.volume[kk] * stencil_.psi(kk, tests_[static_cast<std::size_t>(t)]);
  }
  return lu_.solve(p);
}

template class MomentSystem<1, double>;
template class MomentSystem<2, double>;
template class MomentSystem<3, double>;
template class MomentSystem<1, long double>;
template class MomentSystem<2, long double>;
template class MomentSystem<3, long double>;

}  // namespace mfv
