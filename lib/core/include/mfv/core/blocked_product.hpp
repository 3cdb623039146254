// The dot products of two sets of rows, for long double on x87 as much as for double: every
// entry is summed in ascending index from zero, so the result does not depend on the blocking
// (nor on which other entries are computed), and 2 x 2 blocks keep four sums in registers (one
// load per multiply-add instead of two; x87 has eight registers, no room for a larger block).
#pragma once

#include <cstddef>

namespace mfv {

/// out(t, a, c[t][a]) with c[t][a] = sum_u p[t * nu + u] m[a * nu + u], for t < n_p, a < n_m.
template <typename Scalar, typename Out>
void blocked_product(const Scalar* p, const Scalar* m, std::size_t n_p, std::size_t n_m, std::size_t nu, Out&& out) {
  std::size_t t = 0;
  for (; t + 1 < n_p; t += 2) {
    const Scalar* p0 = p + t * nu;
    const Scalar* p1 = p0 + nu;
    std::size_t a = 0;
    for (; a + 1 < n_m; a += 2) {
      const Scalar* m0 = m + a * nu;
      const Scalar* m1 = m0 + nu;
      Scalar c00 = 0, c01 = 0, c10 = 0, c11 = 0;
      for (std::size_t u = 0; u < nu; ++u) {
        const Scalar x0 = p0[u], x1 = p1[u], y0 = m0[u], y1 = m1[u];
        c00 += x0 * y0;
        c01 += x0 * y1;
        c10 += x1 * y0;
        c11 += x1 * y1;
      }
      out(t, a, c00);
      out(t, a + 1, c01);
      out(t + 1, a, c10);
      out(t + 1, a + 1, c11);
    }
    for (; a < n_m; ++a) {
      const Scalar* m0 = m + a * nu;
      Scalar c0 = 0, c1 = 0;
      for (std::size_t u = 0; u < nu; ++u) {
        c0 += p0[u] * m0[u];
        c1 += p1[u] * m0[u];
      }
      out(t, a, c0);
      out(t + 1, a, c1);
    }
  }
  for (; t < n_p; ++t) {
    const Scalar* p0 = p + t * nu;
    for (std::size_t a = 0; a < n_m; ++a) {
      const Scalar* m0 = m + a * nu;
      Scalar c = 0;
      for (std::size_t u = 0; u < nu; ++u) c += p0[u] * m0[u];
      out(t, a, c);
    }
  }
}

}  // namespace mfv
