// The moment-matching engine: one solver behind shepard, cspm, dsph, rsph-k and rdsph-k.
//
// Given a stencil, a neighbour subset (all of N(i), or S(i) only), test functions psi_t (kernel
// derivatives D^t w, t in `tests`) and a Taylor basis m_a (a in `basis`), the engine assembles
//   M[t][a] = sum_{k in subset} V_k psi_t(rho_k) m_a(rho_k),   m_a(rho) = rho^a / a!,
// factorises it with full pivoting and solves M y = b for right-hand sides
//   b[t] = sum_{k in subset} V_k psi_t(rho_k) g_k
// for any values g_k given per stencil entry. With g_k = f(x_j) and tests = basis = all
// |a| <= k this is RSPH-k (subset N) or RDSPH-k (subset S), and y_a = h^|a| D^a f(x_i) is exact
// for every polynomial of degree <= k on the subset: for f = sum_b c_b m_b(r), b = M c exactly.
// Everything is assembled in the dimensionless frame rho = r / h (the scaled basis of
// docs/mathematics.md, "Schemes"); callers unscale y_a by h^-|a|.
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/schemes/stencil.hpp"

#include <Eigen/Dense>

#include <span>
#include <vector>

namespace mfv {

/// Outcome of a solve, worst first when several are combined.
enum class SolveStatus {
  ok,               ///< full rank, cond <= the threshold
  ill_conditioned,  ///< full rank at working precision but cond above the threshold
  singular,         ///< rank-deficient (including fewer subset particles than unknowns)
};

/// "ok", "ill-conditioned", "singular".
const char* to_string(SolveStatus s);

enum class Subset { all, same_side };

/// Largest system: third order in three dimensions, C(6, 3) = 20 unknowns.
inline constexpr int max_moment_unknowns = 20;

template <int Dim, typename Scalar>
class MomentSystem {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, max_moment_unknowns,
                               max_moment_unknowns>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, max_moment_unknowns, 1>;

  /// Assembles and factorises. tests and basis must have the same size (a square system),
  /// tests given by canonical positions into the stencil's kernel-derivative table. The system
  /// keeps views of stencil, tests and basis (no copies): they must outlive it.
  MomentSystem(const Stencil<Dim, Scalar>& stencil, Subset subset, std::span<const int> tests,
               std::span<const MultiIndex<Dim>> basis);
  ~MomentSystem();
  MomentSystem(const MomentSystem&) = delete;
  MomentSystem& operator=(const MomentSystem&) = delete;

  /// singular if the factorisation is rank-deficient at working precision or the subset has
  /// fewer particles than unknowns; otherwise ok (the caller compares cond() with its threshold).
  bool singular() const { return singular_; }
  /// 1-norm condition number ||M||_1 ||M^-1||_1 of the assembled (scaled) matrix, computed
  /// from the explicit inverse; +inf when singular.
  Scalar cond() const { return cond_; }
  /// Number of stencil entries in the subset.
  int n_used() const { return n_used_; }
  int n_unknowns() const { return static_cast<int>(basis_.size()); }
  const Matrix& matrix() const { return m_; }

  /// y = M^-1 b(g): g holds one value per stencil entry (entries outside the subset are
  /// ignored). Precondition: !singular().
  Vector solve(std::span<const Scalar> g) const;

  /// The effective weights of the scaled unknowns: y = Phi g with Phi = M^-1 P,
  /// P[t][k] = V_k psi_t(rho_k) on the subset and 0 elsewhere; n_unknowns x stencil size.
  /// Precondition: !singular().
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> weights() const;

 private:
  /// P (tests x used entries) and the monomials (basis x used entries), row-major, and the
  /// stencil entries in the subset; M^-1 row by row and P transposed, for weights(): scratch
  /// from a per-thread pool (no allocation per system once warm).
  struct Workspace {
    std::vector<Scalar> p, mono, inverse, p_transposed;
    std::vector<std::size_t> used;
  };
  static Workspace* acquire();
  static void release(Workspace* w);

  const Stencil<Dim, Scalar>& stencil_;
  Workspace* work_;
  Subset subset_;
  std::span<const int> tests_;
  std::span<const MultiIndex<Dim>> basis_;
  Matrix m_, inverse_;
  Eigen::FullPivLU<Matrix> lu_;
  Scalar cond_;
  int n_used_ = 0;
  bool singular_ = false;
};

/// The CSPM gradient system of a stencil over a subset: tests the first kernel derivatives,
/// basis the first-order monomials, M[b][a] = sum V_k dw/drho_b rho_a (unknowns h D_a f).
template <int Dim, typename Scalar>
MomentSystem<Dim, Scalar> gradient_system(const Stencil<Dim, Scalar>& st, Subset subset) {
  static const std::vector<int> tests = [] {
    std::vector<int> t;
    for (int a = 0; a < Dim; ++a) t.push_back(1 + a);  // canonical positions of D_x, D_y, D_z
    return t;
  }();
  static const std::vector<MultiIndex<Dim>> basis = first_derivatives<Dim>();
  return MomentSystem<Dim, Scalar>(st, subset, tests, basis);
}

}  // namespace mfv
