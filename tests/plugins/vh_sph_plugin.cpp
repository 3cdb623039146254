// A version 3 plugin (mfv/schemes/plugin.h) that reads the per-particle smoothing lengths and the
// pair-kernel mode of mfv_stencil_v3 and builds the pair kernel itself: SPH's value
// sum_j V_j f_j W_ij with W_ij = alpha w(|r_j| / H) / H^d per the mode, the cubic spline's shape
// w, alpha read off the stencil's own self entry (W(0, h_i) = alpha w(0) / h_i^d). It claims to
// equal the built-in sph (same_as), so the suite compares the two to round-off on every case: a
// plugin that read h or the mode otherwise would differ. The second scheme swaps gather and
// scatter (a deliberate misreading) and must be caught by the same comparison.
// Cubic spline only (the stencil does not name its kernel): judge it on cubic cases.
#include <mfv/schemes/plugin.h>

#include <cfloat>
#include <cmath>

namespace {

long double cubic(long double q) {
  if (q < 1) return 2.0L / 3 - q * q + 0.5L * q * q * q;
  if (q < 2) return (2 - q) * (2 - q) * (2 - q) / 6;
  return 0;
}

template <bool Swapped>
int evaluate(void*, const mfv_stencil_v1* stencil, long double* out, long double* cond, char*, size_t) {
  // mfverify passes every scheme an mfv_stencil_v3 (its first member is the version 1 stencil).
  const auto* s = reinterpret_cast<const mfv_stencil_v3*>(stencil);
  const mfv_stencil_v1& v = s->v1;
  const long double hi = v.h;
  const long double alpha = v.kernel[v.self * v.n_kernel_terms] * std::pow(hi, v.dim) / cubic(0);
  int mode = s->h ? s->h_mode : MFV_H_GATHER;
  if (Swapped && mode == MFV_H_GATHER) mode = MFV_H_SCATTER;
  else if (Swapped && mode == MFV_H_SCATTER) mode = MFV_H_GATHER;
  long double sum = 0;
  for (long k = 0; k < v.n; ++k) {
    long double r2 = 0;
    for (int a = 0; a < v.dim; ++a) r2 += v.r[k * v.dim + a] * v.r[k * v.dim + a];
    const long double r = std::sqrt(r2), hj = s->h ? s->h[k] : hi;
    const auto w = [&](long double H) { return alpha * cubic(r / H) / std::pow(H, v.dim); };
    long double pair = 0;
    switch (mode) {
      case MFV_H_GATHER: pair = w(hi); break;
      case MFV_H_SCATTER: pair = w(hj); break;
      case MFV_H_MEAN: pair = w((hi + hj) / 2); break;
      default: pair = (w(hi) + w(hj)) / 2; break;
    }
    sum += v.volume[k] * v.f[k] * pair;
  }
  out[0] = sum;
  *cond = 1;
  return MFV_STATUS_OK;
}

const mfv_scheme_v2 schemes[] = {
    {{"vh-sph", 7, 0, {-1, -1, -1, -1}, 0, 0, 0, LDBL_EPSILON, "sph", nullptr, evaluate<false>}, 0, nullptr, nullptr, 0, nullptr},
    {{"vh-sph-swapped", 7, 0, {-1, -1, -1, -1}, 0, 0, 0, LDBL_EPSILON, "sph", nullptr, evaluate<true>}, 0, nullptr, nullptr, 0,
     nullptr},
};
const mfv_plugin_v2 plugin{MFV_PLUGIN_ABI_VERSION_3, "per-particle h probe", 2, schemes};

}  // namespace

extern "C" const mfv_plugin_v1* mfv_plugin_entry(void) { return reinterpret_cast<const mfv_plugin_v1*>(&plugin); }
