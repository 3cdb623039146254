// An MFVerify plugin: the corrective SPH method (CSPM) written as a user would write it in their
// own solver, in double precision, against nothing but the C ABI of <mfv/schemes/plugin.h>.
//
//   value     f(x_i) ~ sum_j V_j f_j W_ij / sum_j V_j W_ij                (reproduces constants)
//   gradient  B g = sum_j V_j (f_j - f_i) dW_ij,  B[b][a] = sum_j V_j dW_ij/dx_b r_ja
//             (dW/dx_b with respect to x_j, r_j = x_j - x_i)                (reproduces linears)
//
// Build: see examples/CMakeLists.txt (find_package(MFVerify), mfverify_add_plugin). Check it:
//   mfverify run --plugin ./libcspm_plugin.so
#include <mfv/schemes/plugin.h>

#include <cfloat>
#include <cmath>
#include <cstdio>

namespace {

using real = double;  // the arithmetic of "the user's solver"

/// Solves the d x d system A x = b by Gaussian elimination with partial pivoting; returns false
/// if a pivot vanishes. inv receives A^-1 (for the condition number).
bool solve(int d, real a[3][3], real b[3], real x[3], real inv[3][3]) {
  real m[3][7];
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < d; ++c) m[r][c] = a[r][c];
    for (int c = 0; c < d; ++c) m[r][d + c] = r == c ? 1 : 0;
    m[r][2 * d] = b[r];
  }
  for (int c = 0; c < d; ++c) {
    int p = c;
    for (int r = c + 1; r < d; ++r)
      if (std::fabs(m[r][c]) > std::fabs(m[p][c])) p = r;
    if (m[p][c] == 0) return false;
    for (int k = 0; k <= 2 * d; ++k) {
      const real t = m[c][k];
      m[c][k] = m[p][k];
      m[p][k] = t;
    }
    for (int r = 0; r < d; ++r) {
      if (r == c) continue;
      const real f = m[r][c] / m[c][c];
      for (int k = c; k <= 2 * d; ++k) m[r][k] -= f * m[c][k];
    }
  }
  for (int r = 0; r < d; ++r) {
    x[r] = m[r][2 * d] / m[r][r];
    for (int c = 0; c < d; ++c) inv[r][c] = m[r][d + c] / m[r][r];
  }
  return true;
}

real norm1(int d, real a[3][3]) {
  real best = 0;
  for (int c = 0; c < d; ++c) {
    real s = 0;
    for (int r = 0; r < d; ++r) s += std::fabs(a[r][c]);
    if (s > best) best = s;
  }
  return best;
}

int cspm(void*, const mfv_stencil_v1* s, long double* out, long double* cond, char* message, size_t size) {
  const int d = s->dim;
  const int nt = s->n_kernel_terms;  // canonical order: W, dW/dx, dW/dy, dW/dz, ...
  if (s->kernel_order < 1) {
    std::snprintf(message, size, "needs first kernel derivatives");
    return MFV_STATUS_ERROR;
  }
  real num = 0, den = 0;
  real b[3][3] = {}, rhs[3] = {};
  const real fi = static_cast<real>(s->f[s->self]);
  for (long j = 0; j < s->n; ++j) {
    const real v = static_cast<real>(s->volume[j]);
    const real w = static_cast<real>(s->kernel[j * nt]);
    num += v * static_cast<real>(s->f[j]) * w;
    den += v * w;
    for (int bb = 0; bb < d; ++bb) {
      const real dw = static_cast<real>(s->kernel[j * nt + 1 + bb]);
      rhs[bb] += v * (static_cast<real>(s->f[j]) - fi) * dw;
      for (int a = 0; a < d; ++a) b[bb][a] += v * dw * static_cast<real>(s->r[j * d + a]);
    }
  }
  if (den == 0) return MFV_STATUS_SINGULAR;
  out[0] = num / den;
  real g[3], inv[3][3];
  if (!solve(d, b, rhs, g, inv)) return MFV_STATUS_SINGULAR;
  for (int a = 0; a < d; ++a) out[1 + a] = g[a];
  *cond = norm1(d, b) * norm1(d, inv);
  return MFV_STATUS_OK;
}

const mfv_scheme_v1 schemes[] = {{
    "user-cspm",  // name
    1 | 2 | 4,    // 1D, 2D, 3D
    1,            // value and gradient
    {0, 1, -1, -1},  // value reproduces constants, the gradient linear fields
    0,            // one polynomial across the support (no side-by-side claim)
    1,            // first kernel derivatives
    0,            // no prior gradient
    DBL_EPSILON,  // computed in double
    "cspm",       // claims to equal the built-in cspm: values compared to round-off
    nullptr,      // no user data
    cspm,
}};

const mfv_plugin_v1 plugin{MFV_PLUGIN_ABI_VERSION, "example CSPM plugin", 1, schemes};

}  // namespace

extern "C" const mfv_plugin_v1* mfv_plugin_entry(void) { return &plugin; }
