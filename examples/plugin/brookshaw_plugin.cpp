// An MFVerify plugin of ABI version 2: Brookshaw's Laplacian as a solver's viscous term computes
// it, in double, against nothing but the C ABI of <mfv/schemes/plugin.h>. Version 2 lets a scheme
// output an operator ("lap") instead of, or after, its derivatives, with its own claim.
//
//   lap f(x_i) ~ 2 sum_{j != i} V_j (f_i - f_j) (x_ij . grad_i W_ij) / |x_ij|^2
//
// With the stencil's r_j = x_j - x_i and the kernel's gradient g_j with respect to x_j,
// x_ij . grad_i W_ij = (-r_j) . (-g_j) = r_j . g_j. It reproduces constants only on perturbed
// particles (claim 0) and claims to equal the built-in brookshaw.
//
// Build: see examples/CMakeLists.txt. Check it:
//   mfverify run --plugin ./libbrookshaw_plugin.so
#include <mfv/schemes/plugin.h>

#include <cfloat>
#include <cstdio>

namespace {

using real = double;

int brookshaw(void*, const mfv_stencil_v1* s, long double* out, long double* cond, char* message, size_t size) {
  const int d = s->dim, nt = s->n_kernel_terms;  // kernel terms: W, dW/dx, dW/dy, dW/dz, ...
  if (s->kernel_order < 1) {
    std::snprintf(message, size, "needs first kernel derivatives");
    return MFV_STATUS_ERROR;
  }
  const real fi = static_cast<real>(s->f[s->self]);
  real lap = 0, amplification = 0;
  for (long j = 0; j < s->n; ++j) {
    if (j == s->self) continue;
    real rg = 0, rr = 0;
    for (int a = 0; a < d; ++a) {
      const real r = static_cast<real>(s->r[j * d + a]);
      rg += r * static_cast<real>(s->kernel[j * nt + 1 + a]);
      rr += r * r;
    }
    const real c = 2 * static_cast<real>(s->volume[j]) * rg / rr;
    lap += c * (fi - static_cast<real>(s->f[j]));
    amplification += 2 * (c < 0 ? -c : c);
  }
  out[0] = lap;
  // No system is solved; the pair sum amplifies round-off by h^2 sum |coefficients| (as the built-in reports).
  const real h = static_cast<real>(s->h);
  *cond = amplification * h * h > 1 ? amplification * h * h : 1;
  return MFV_STATUS_OK;
}

const char* const operators[] = {"lap"};
const int operator_claims[] = {0};

const mfv_scheme_v2 schemes[] = {{
    {
        "user-brookshaw",  // name
        1 | 2 | 4,         // 1D, 2D, 3D
        -1,                // no derivatives: the operator only
        {-1, -1, -1, -1},  // (no derivative claims)
        0,                 // one polynomial across the support
        1,                 // first kernel derivatives
        0,                 // no prior gradient
        DBL_EPSILON,       // computed in double
        "brookshaw",       // claims to equal the built-in brookshaw
        nullptr,
        brookshaw,
    },
    1, operators, operator_claims,  // one operator output, lap, reproducing constants
    0, nullptr,                     // no conservation claims (it has no gradient)
}};

const mfv_plugin_v2 plugin{MFV_PLUGIN_ABI_VERSION_2, "example Brookshaw plugin (ABI version 2)", 1, schemes};

}  // namespace

extern "C" const mfv_plugin_v1* mfv_plugin_entry(void) { return reinterpret_cast<const mfv_plugin_v1*>(&plugin); }
