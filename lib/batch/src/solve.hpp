// What the batch loops solve per particle from its moments: the schemes (Kind) and their outputs,
// the closed-form inverse of the gradient matrix with its condition number and residual
// certificate, and solve().
// An internal header of the batch module (lib/batch/src): its definitions have internal linkage
// (an unnamed namespace), as when the module was one translation unit, so that each translation
// unit that includes it compiles and inlines its own copy.
#pragma once

#include "simd.hpp"
#include "sums.hpp"

#include "mfv/core/multi_index.hpp"
#include "mfv/core/output.hpp"

#include <cstddef>
#include <limits>
#include <vector>

namespace mfv {

namespace {

enum class Kind { sph, shepard, cspm };

/// Outputs per particle: the value, and the gradient unless shepard (batch_outputs()).
template <Kind K, int Dim>
constexpr std::size_t n_outputs = K == Kind::shepard ? 1 : 1 + Dim;

template <int Dim>
std::vector<Output<Dim>> batch_outputs(Kind k) {
  auto b = taylor_basis<Dim>(1);
  if (k == Kind::shepard) b.resize(n_outputs<Kind::shepard, Dim>);
  return derivative_outputs<Dim>(b);
}

/// The full Dim x Dim matrix of the symmetric B from its n_sym entries b (row by row, upper part).
template <int Dim, typename S>
void expand_symmetric(const S (&b)[n_sym<Dim>], S (&m)[Dim][Dim]) {
  int e = 0;
  for (int a = 0; a < Dim; ++a)
    for (int c = a; c < Dim; ++c) m[a][c] = m[c][a] = b[e++];
}

/// The closed-form inverse of the symmetric gradient matrix B (its n_sym entries b) and its
/// 1-norm condition number |B|_1 |B^-1|_1 (S: a scalar, or VD for vector_lanes particles with
/// the same operations in each lane).
template <int Dim, typename S>
S invert_gradient_matrix(const S (&b)[n_sym<Dim>], S (&inv)[Dim][Dim], S& det) {
  S m[Dim][Dim];
  expand_symmetric<Dim>(b, m);
  // One division, by det, then products: the divider is the slowest unit in the finish (2D
  // double: one division by det where there would be four).
  if constexpr (Dim == 1) {
    det = m[0][0];
    inv[0][0] = S(1) / det;
  } else if constexpr (Dim == 2) {
    det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    const S inv_det = S(1) / det;
    inv[0][0] = m[1][1] * inv_det;
    inv[1][1] = m[0][0] * inv_det;
    inv[0][1] = -m[0][1] * inv_det;
    inv[1][0] = -m[1][0] * inv_det;
  } else {
    S cof[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
        cof[r][c] = m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1];
      }
    det = m[0][0] * cof[0][0] + m[0][1] * cof[0][1] + m[0][2] * cof[0][2];
    const S inv_det = S(1) / det;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) inv[r][c] = cof[c][r] * inv_det;
  }
  S norm = 0, inv_norm = 0;
  for (int c = 0; c < Dim; ++c) {
    S col = 0, icol = 0;
    for (int r = 0; r < Dim; ++r) {
      col += vabs(m[r][c]);
      icol += vabs(inv[r][c]);
    }
    norm = vmax(norm, col);
    inv_norm = vmax(inv_norm, icol);
  }
  return norm * inv_norm;
}

/// ||I - X B||_1 for a computed inverse X of the symmetric B (its n_sym entries b). Below 1/2 it
/// certifies that B is invertible and that |B^-1|_1 <= |X|_1 / (1 - 1/2) (B^-1 = (X B)^-1 X), so
/// the condition number from X is within a factor 2 of the true one, up to the product's own
/// rounding (about Dim eps cond: 1e-7 at the default cond_max). The closed form alone is no
/// such certificate: for a rank-1 B (3D, all neighbours on a line through x_i) the rounded cofactors and determinant
/// are noise of the same order, and X can look well conditioned (cond 4e2-4e4 on a line of
/// particles, where evaluate()'s rank-revealing LU reports singular).
template <int Dim, typename S>
S inverse_residual(const S (&b)[n_sym<Dim>], const S (&inv)[Dim][Dim]) {
  S m[Dim][Dim];
  expand_symmetric<Dim>(b, m);
  S norm = 0;
  for (int c = 0; c < Dim; ++c) {
    S col = 0;
    for (int r = 0; r < Dim; ++r) {
      S xb = 0;
      for (int k = 0; k < Dim; ++k) xb += inv[r][k] * m[k][c];
      col += vabs(S(r == c ? 1 : 0) - xb);
    }
    norm = vmax(norm, col);
  }
  return norm;
}

/// y = B^-1 g.
template <int Dim, typename S>
void apply_inverse(const S (&inv)[Dim][Dim], const S (&g)[Dim], S (&y)[Dim]) {
  for (int r = 0; r < Dim; ++r) {
    y[r] = 0;
    for (int c = 0; c < Dim; ++c) y[r] += inv[r][c] * g[c];
  }
}

/// What the moments give (S: one particle in a scalar, or vector_lanes particles in VD, with the
/// same operations in each lane): the outputs, the largest condition number of the systems
/// solved (1 for sph; +inf where a system is singular, as evaluate() reports it) and whether one
/// was singular. The moments are in rho = (x_j - x_i) / h; `count` is the neighbour count.
template <int Dim, typename S>
struct Solved {
  S out[1 + Dim] = {};
  S cond = S(1);
  Mask<S> singular = Mask<S>(false);
};

template <Kind K, int Dim, typename S, typename E>
Solved<Dim, S> solve(const Moments<Dim, S>& m, S count, E w_scale, E h) {
  constexpr E inf = std::numeric_limits<E>::infinity();
  Solved<Dim, S> r;
  const E inv_h = E(1) / h;  // a scalar: once per queue
  if constexpr (K == Kind::sph) {
    r.out[0] = m.s1 * w_scale;
    for (int a = 0; a < Dim; ++a) r.out[1 + a] = -m.g[a] * (w_scale * inv_h);
  } else {
    // Shepard: the 1 x 1 moment system sum V w (its condition number |m| |1/m|).
    const auto ok = (m.s0 != S(0)) && visfinite(m.s0);
    const S inv_s0 = S(1) / m.s0;
    r.cond = pick(ok, vabs(m.s0) * vabs(inv_s0), S(inf));
    r.out[0] = m.s1 * inv_s0;
    r.singular = !ok;
    if constexpr (K == Kind::cspm) {
      // The gradient system B y = g by its closed-form inverse: singular with fewer than Dim
      // neighbours, a zero determinant, cond > 1 / (eps Dim) (or not finite), or an inverse
      // that its residual does not certify (inverse_residual()).
      S inv[Dim][Dim], det, y[Dim];
      const S cond_g = invert_gradient_matrix<Dim>(m.b, inv, det);
      const auto ok_g = (count >= S(Dim)) && (det != S(0)) && visfinite(cond_g) &&
                        (cond_g * S(std::numeric_limits<E>::epsilon()) * S(Dim) < S(1)) &&
                        (inverse_residual<Dim>(m.b, inv) <= S(E(0.5)));
      apply_inverse<Dim>(inv, m.g, y);
      for (int a = 0; a < Dim; ++a) r.out[1 + a] = y[a] * inv_h;
      r.cond = vmax(r.cond, pick(ok_g, cond_g, S(inf)));
      r.singular = r.singular || !ok_g;
    }
  }
  return r;
}

}  // namespace

}  // namespace mfv
