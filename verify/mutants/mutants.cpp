// Mutants: deliberately broken variants of the built-in schemes, as a plugin (C ABI only), to
// measure the detection power of the suite (`mfverify mutants`, docs/plugins.md "Mutants").
//
// Every mutant declares the claims of the scheme it was derived from and `same_as` that scheme:
// the suite must flag it, by the reproduction check (the claim is broken), the moment check, or
// the same-as check (consistent, but not the operator it claims to be). The unmutated twins
// (`ok-*`, the same code with no fault switched on) must pass everything: they show that the
// faults, not the re-implementation, are what gets caught.
//
// The schemes are written afresh from their definitions (docs/mathematics.md, "Schemes"; not copied from lib/schemes): Shepard,
// CSPM, DSPH with a prior gradient, and moment matching rsph-k / rdsph-k assembled in the scaled
// basis r/h with test functions h^|t| D^t W, solved by Gauss-Jordan with partial pivoting.
#include "mfv/schemes/plugin.h"

#include <array>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace {

using Real = long double;  // the reference scalar (mfv::Real; this plugin sees only the C ABI)

enum class Base { shepard, cspm, dsph, rsph, rdsph };

enum Fault : unsigned {
  none = 0,
  shepard_unnormalised = 1u << 0,   // value = sum V f W (no division by sum V W)
  numerator_without_self = 1u << 1, // self term left out of the Shepard numerator only
  gradient_sign = 1u << 2,          // rhs uses f_i - f_j
  b_transposed = 1u << 3,           // CSPM: B[a][b] instead of B[b][a]; moment matrix transposed
  no_difference = 1u << 4,          // CSPM rhs uses f_j instead of f_j - f_i
  no_factorial = 1u << 5,             // Taylor monomials r^b without 1/b!
  dropped_cross_term = 1u << 6,     // the mixed second-order term left out of the value and gradient rows
  h_power = 1u << 7,                // second derivatives unscaled by 1/h instead of 1/h^2
  all_neighbours = 1u << 8,         // rdsph assembled over all neighbours (N instead of S)
  other_side = 1u << 9,             // rdsph assembled over the other side and i
  prior_sign = 1u << 10,            // DSPH: -g_i as the prior gradient
  volume_inverted = 1u << 11,       // V = rho / m instead of m / rho
  last_shell_dropped = 1u << 12,    // neighbours beyond 80 % of the farthest one left out
  wrt_xi = 1u << 13,                // kernel derivative with respect to x_i (sign flipped everywhere)
  mixed_convention = 1u << 14,      // kernel derivative w.r.t. x_i in B, w.r.t. x_j in the rhs
  float_arithmetic = 1u << 15,      // computed in float while declaring long double's round-off
  stale_self = 1u << 16,            // f_i read from the wrong stencil entry (off by one)
  self_excluded = 1u << 17,         // particle i left out of every sum (also of the moments)
  kernel_h_power = 1u << 18,        // kernel derivatives scaled by 1/h^d instead of 1/h^(d+1)
};

struct Mutant {
  Base base;
  int order;  // rsph / rdsph order
  unsigned faults;
};

// Canonical multi-indices with |a| <= k (plugin.h): by degree, then descending x, then y.
std::vector<std::array<int, 3>> basis(int dim, int k) {
  std::vector<std::array<int, 3>> b;
  for (int p = 0; p <= k; ++p)
    for (int x = p; x >= 0; --x)
      for (int y = (dim >= 2 ? p - x : 0); y >= 0; --y) {
        const int z = p - x - y;
        if ((dim < 3 && z != 0) || (dim < 2 && y != 0)) continue;
        b.push_back({x, y, z});
      }
  return b;
}

int degree(const std::array<int, 3>& a) { return a[0] + a[1] + a[2]; }

Real factorial(int n) { return n <= 1 ? 1 : n * factorial(n - 1); }

// Gauss-Jordan with partial pivoting on an n x n system (row-major a), several right-hand sides
// are not needed: one rhs, and the inverse for the 1-norm condition number.
template <typename T>
bool solve(int n, std::vector<T> a, std::vector<T>& x, Real& cond) {
  std::vector<T> inv(static_cast<std::size_t>(n * n), T(0));
  for (int r = 0; r < n; ++r) inv[static_cast<std::size_t>(r * n + r)] = 1;
  const auto at = [n](std::vector<T>& m, int r, int c) -> T& { return m[static_cast<std::size_t>(r * n + c)]; };
  std::vector<T> orig = a;
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::fabs(at(a, r, c)) > std::fabs(at(a, p, c))) p = r;
    if (at(a, p, c) == T(0)) return false;
    for (int k = 0; k < n; ++k) {
      std::swap(at(a, c, k), at(a, p, k));
      std::swap(at(inv, c, k), at(inv, p, k));
    }
    std::swap(x[static_cast<std::size_t>(c)], x[static_cast<std::size_t>(p)]);
    for (int r = 0; r < n; ++r) {
      if (r == c) continue;
      const T m = at(a, r, c) / at(a, c, c);
      if (m == T(0)) continue;
      for (int k = 0; k < n; ++k) {
        at(a, r, k) -= m * at(a, c, k);
        at(inv, r, k) -= m * at(inv, c, k);
      }
      x[static_cast<std::size_t>(r)] -= m * x[static_cast<std::size_t>(c)];
    }
  }
  for (int r = 0; r < n; ++r) {
    x[static_cast<std::size_t>(r)] /= at(a, r, r);
    for (int k = 0; k < n; ++k) at(inv, r, k) /= at(a, r, r);
  }
  const auto norm1 = [&](std::vector<T>& m) {
    Real best = 0;
    for (int c = 0; c < n; ++c) {
      Real s = 0;
      for (int r = 0; r < n; ++r) s += std::fabs(static_cast<Real>(at(m, r, c)));
      best = std::max(best, s);
    }
    return best;
  };
  cond = norm1(orig) * norm1(inv);
  return std::isfinite(cond);
}

/// One evaluation of a mutant at a stencil, in arithmetic T: the pieces of the schemes, each with
/// the faults that apply to it.
template <typename T>
class Evaluation {
 public:
  Evaluation(const Mutant& m, const mfv_stencil_v1* s)
      : m_(m), s_(s), d_(s->dim), nt_(s->n_kernel_terms), f_(m.faults), h_(s->h), side_i_(s->side[s->self]) {
    for (long j = 0; j < s->n; ++j) r_max_ = std::max(r_max_, std::sqrt(r2(j)));
    const long fi_index = (f_ & stale_self) ? (s->self + 1) % s->n : s->self;
    fi_ = T(s->f[fi_index]);
  }

  int run(long double* out, long double* cond_out) const {
    if (m_.base == Base::shepard) {
      out[0] = static_cast<long double>(shepard(false));
      *cond_out = 1;
      return MFV_STATUS_OK;
    }
    if (m_.base == Base::cspm || m_.base == Base::dsph) return pairwise_gradient(out, cond_out);
    return moment_matching(out, cond_out);
  }

 private:
  Real r2(long j) const {
    Real v = 0;
    for (int a = 0; a < d_; ++a) v += s_->r[j * d_ + a] * s_->r[j * d_ + a];
    return v;
  }

  /// The neighbour subset: all of N(i), or the same side only (with the faults that change it).
  bool in_subset(long j, bool same_side_only) const {
    if ((f_ & self_excluded) && j == s_->self) return false;
    if ((f_ & last_shell_dropped) && std::sqrt(r2(j)) > Real(0.8) * r_max_) return false;
    if (!same_side_only || (f_ & all_neighbours)) return true;
    if (f_ & other_side) return j == s_->self || s_->side[j] != side_i_;
    return s_->side[j] == side_i_;
  }

  T volume(long j) const { return (f_ & volume_inverted) ? T(1 / s_->volume[j]) : T(s_->volume[j]); }

  /// D^t W with respect to x_j (t in canonical order, index into the stencil's kernel array).
  T kernel(long j, int t, bool in_matrix) const {
    Real v = s_->kernel[j * nt_ + t];
    if (t >= 1 && t <= d_) {  // first derivatives
      if (f_ & wrt_xi) v = -v;
      if ((f_ & mixed_convention) && in_matrix) v = -v;
      if (f_ & kernel_h_power) v *= h_;
    }
    return T(v);
  }

  /// Shepard value (shepard, cspm, dsph): dsph replaces the other side's values by f_i.
  T shepard(bool dsph) const {
    T num = 0, den = 0;
    for (long j = 0; j < s_->n; ++j) {
      if (!in_subset(j, false)) continue;
      const T w = volume(j) * kernel(j, 0, false);
      const T fj = dsph && s_->side[j] != side_i_ ? fi_ : T(s_->f[j]);
      if (!((f_ & numerator_without_self) && j == s_->self)) num += w * fj;
      den += w;
    }
    if (f_ & shepard_unnormalised) return num;
    return num / den;
  }

  /// cspm and dsph: the Shepard value and the gradient of B g = sum V (f_j - f_i) grad W.
  int pairwise_gradient(long double* out, long double* cond_out) const {
    if (s_->kernel_order < 1) return MFV_STATUS_ERROR;
    const int d = d_;
    out[0] = static_cast<long double>(shepard(m_.base == Base::dsph));
    std::vector<T> b(static_cast<std::size_t>(d * d), T(0)), rhs(static_cast<std::size_t>(d), T(0));
    for (long j = 0; j < s_->n; ++j) {
      if (!in_subset(j, false)) continue;
      T diff;
      if (m_.base == Base::dsph && s_->side[j] != side_i_) {
        diff = 0;
        for (int a = 0; a < d; ++a)
          diff += T(s_->r[j * d + a]) * T((f_ & prior_sign) ? -s_->prior_gradient[a] : s_->prior_gradient[a]);
      } else {
        diff = (f_ & no_difference) ? T(s_->f[j]) : T(s_->f[j]) - fi_;
        if (f_ & gradient_sign) diff = -diff;
      }
      for (int bb = 0; bb < d; ++bb) {
        rhs[static_cast<std::size_t>(bb)] += volume(j) * diff * kernel(j, 1 + bb, false);
        for (int a = 0; a < d; ++a) {
          const int row = (f_ & b_transposed) ? a : bb, col = (f_ & b_transposed) ? bb : a;
          b[static_cast<std::size_t>(row * d + col)] += volume(j) * kernel(j, 1 + bb, true) * T(s_->r[j * d + a]);
        }
      }
    }
    Real cond = 1;
    if (!solve<T>(d, b, rhs, cond)) return MFV_STATUS_SINGULAR;
    for (int a = 0; a < d; ++a) out[1 + a] = static_cast<long double>(rhs[static_cast<std::size_t>(a)]);
    *cond_out = cond;
    return MFV_STATUS_OK;
  }

  /// Moment matching: sum_j V_j h^|t| D^t W_j f_j = sum_b (h^|b| D^b f_i) sum_j V_j h^|t| D^t W_j m_b(r_j / h).
  int moment_matching(long double* out, long double* cond_out) const {
    const int d = d_;
    const auto bs = basis(d, m_.order);
    const int n = static_cast<int>(bs.size());
    std::vector<T> mat(static_cast<std::size_t>(n * n), T(0)), rhs(static_cast<std::size_t>(n), T(0));
    for (long j = 0; j < s_->n; ++j) {
      if (!in_subset(j, m_.base == Base::rdsph)) continue;
      std::vector<T> mono(static_cast<std::size_t>(n));
      for (int b = 0; b < n; ++b) {
        Real v = 1;
        for (int a = 0; a < d; ++a) v *= std::pow(s_->r[j * d + a] / h_, bs[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)]);
        if (!(f_ & no_factorial))
          for (int a = 0; a < d; ++a) v /= factorial(bs[static_cast<std::size_t>(b)][static_cast<std::size_t>(a)]);
        mono[static_cast<std::size_t>(b)] = T(v);
      }
      for (int t = 0; t < n; ++t) {
        const T psi = volume(j) * kernel(j, t, true) * T(std::pow(h_, degree(bs[static_cast<std::size_t>(t)])));
        rhs[static_cast<std::size_t>(t)] += psi * T(s_->f[j]);
        for (int b = 0; b < n; ++b) {
          const auto& bb = bs[static_cast<std::size_t>(b)];
          const bool cross = degree(bb) == 2 && (bb[0] == 1 || bb[1] == 1) && bb[0] < 2 && bb[1] < 2 && bb[2] < 2;
          if ((f_ & dropped_cross_term) && cross && degree(bs[static_cast<std::size_t>(t)]) < 2) continue;
          const int row = (f_ & b_transposed) ? b : t, col = (f_ & b_transposed) ? t : b;
          mat[static_cast<std::size_t>(row * n + col)] += psi * mono[static_cast<std::size_t>(b)];
        }
      }
    }
    Real cond = 1;
    if (!solve<T>(n, mat, rhs, cond)) return MFV_STATUS_SINGULAR;
    for (int b = 0; b < n; ++b) {
      const int p = degree(bs[static_cast<std::size_t>(b)]);
      const int unscale = (f_ & h_power) && p == 2 ? 1 : p;
      out[b] = static_cast<long double>(rhs[static_cast<std::size_t>(b)]) / std::pow(h_, unscale);
    }
    *cond_out = cond;
    return MFV_STATUS_OK;
  }

  const Mutant& m_;
  const mfv_stencil_v1* s_;
  int d_, nt_;
  unsigned f_;
  Real h_;
  int side_i_;
  Real r_max_ = 0;
  T fi_ = 0;
};

int evaluate(void* user, const mfv_stencil_v1* s, long double* out, long double* cond, char* message, size_t size) {
  const auto& m = *static_cast<const Mutant*>(user);
  if (s->n <= 0 || s->self < 0 || s->self >= s->n) {
    std::snprintf(message, size, "empty stencil");
    return MFV_STATUS_ERROR;
  }
  return (m.faults & float_arithmetic) ? Evaluation<float>(m, s).run(out, cond) : Evaluation<Real>(m, s).run(out, cond);
}

// name, base scheme (same_as), derivative order, claims per |a|, piecewise, kernel order, prior
struct Entry {
  const char* name;
  const char* same_as;
  Mutant mutant;
  int derivative_order;
  std::array<int, 4> claims;
  int piecewise, kernel_order, prior;
};

const Entry entries[] = {
    // the unmutated twins
    {"ok-shepard", "shepard", {Base::shepard, 0, none}, 0, {0, -1, -1, -1}, 0, 0, 0},
    {"ok-cspm", "cspm", {Base::cspm, 1, none}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"ok-dsph", "dsph", {Base::dsph, 1, none}, 1, {0, 1, -1, -1}, 1, 1, 1},
    {"ok-rsph1", "rsph1", {Base::rsph, 1, none}, 1, {1, 1, -1, -1}, 0, 1, 0},
    {"ok-rsph2", "rsph2", {Base::rsph, 2, none}, 2, {2, 2, 2, -1}, 0, 2, 0},
    {"ok-rdsph1", "rdsph1", {Base::rdsph, 1, none}, 1, {1, 1, -1, -1}, 1, 1, 0},
    // the mutants
    {"mutant-shepard-unnormalised", "shepard", {Base::shepard, 0, shepard_unnormalised}, 0, {0, -1, -1, -1}, 0, 0, 0},
    {"mutant-shepard-numerator-without-self", "shepard", {Base::shepard, 0, numerator_without_self}, 0, {0, -1, -1, -1}, 0, 0, 0},
    {"mutant-shepard-volume-rho-over-m", "shepard", {Base::shepard, 0, volume_inverted}, 0, {0, -1, -1, -1}, 0, 0, 0},
    {"mutant-cspm-gradient-sign", "cspm", {Base::cspm, 1, gradient_sign}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-b-transposed", "cspm", {Base::cspm, 1, b_transposed}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-no-difference", "cspm", {Base::cspm, 1, no_difference}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-stale-self", "cspm", {Base::cspm, 1, stale_self}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-last-shell-dropped", "cspm", {Base::cspm, 1, last_shell_dropped}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-mixed-convention", "cspm", {Base::cspm, 1, mixed_convention}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-wrt-xi", "cspm", {Base::cspm, 1, wrt_xi}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-kernel-h-power", "cspm", {Base::cspm, 1, kernel_h_power}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-volume-rho-over-m", "cspm", {Base::cspm, 1, volume_inverted}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-cspm-float", "cspm", {Base::cspm, 1, float_arithmetic}, 1, {0, 1, -1, -1}, 0, 1, 0},
    {"mutant-dsph-prior-sign", "dsph", {Base::dsph, 1, prior_sign}, 1, {0, 1, -1, -1}, 1, 1, 1},
    {"mutant-rsph1-self-excluded", "rsph1", {Base::rsph, 1, self_excluded}, 1, {1, 1, -1, -1}, 0, 1, 0},
    {"mutant-rsph2-factorial", "rsph2", {Base::rsph, 2, no_factorial}, 2, {2, 2, 2, -1}, 0, 2, 0},
    {"mutant-rsph2-dropped-cross-term", "rsph2", {Base::rsph, 2, dropped_cross_term}, 2, {2, 2, 2, -1}, 0, 2, 0},
    {"mutant-rsph2-h-power", "rsph2", {Base::rsph, 2, h_power}, 2, {2, 2, 2, -1}, 0, 2, 0},
    {"mutant-rsph2-transposed", "rsph2", {Base::rsph, 2, b_transposed}, 2, {2, 2, 2, -1}, 0, 2, 0},
    {"mutant-rdsph1-all-neighbours", "rdsph1", {Base::rdsph, 1, all_neighbours}, 1, {1, 1, -1, -1}, 1, 1, 0},
    {"mutant-rdsph1-other-side", "rdsph1", {Base::rdsph, 1, other_side}, 1, {1, 1, -1, -1}, 1, 1, 0},
};

constexpr int n_entries = sizeof(entries) / sizeof(entries[0]);

struct Table {
  std::array<mfv_scheme_v1, n_entries> schemes{};
  mfv_plugin_v1 plugin{};
  Table() {
    for (int k = 0; k < n_entries; ++k) {
      const Entry& e = entries[k];
      mfv_scheme_v1& s = schemes[static_cast<std::size_t>(k)];
      s.name = e.name;
      s.dimensions = 1 | 2 | 4;
      s.derivative_order = e.derivative_order;
      for (int a = 0; a < 4; ++a) s.claimed_degree[a] = e.claims[static_cast<std::size_t>(a)];
      s.piecewise = e.piecewise;
      s.kernel_order = e.kernel_order;
      s.needs_prior_gradient = e.prior;
      s.epsilon = LDBL_EPSILON;
      s.same_as = e.same_as;
      s.user = const_cast<Mutant*>(&e.mutant);
      s.evaluate = evaluate;
    }
    plugin = {MFV_PLUGIN_ABI_VERSION, "MFVerify mutants", n_entries, schemes.data()};
  }
};

}  // namespace

extern "C" const mfv_plugin_v1* mfv_plugin_entry(void) {
  static const Table table;
  return &table.plugin;
}
