// An independent high-precision twin of the reference library: the oracle of the tests and of
// `mfverify oracle`. Header-only; include it only where it is needed (Boost.Multiprecision is
// heavy to compile).
//
// Independent of the library in every step it can be:
//  - 50 significant decimal digits (Boost.Multiprecision cpp_bin_float_50);
//  - kernel derivatives by automatic differentiation (truncated multivariate Taylor series,
//    "jets", of W(|r|) through sqrt), not by the library's closed-form radial formulas;
//  - kernel normalisation by Gauss-Legendre quadrature of the profile, not the printed constants;
//  - neighbours by brute force; the moment systems assembled in the unscaled physical basis and
//    solved by Gaussian elimination with partial pivoting, not the scaled full-pivot LU.
// What it shares with the library is only the definition of the schemes (docs/mathematics.md,
// "Schemes").
#pragma once

#include "mfv/core/multi_index.hpp"

#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include <array>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mfv::oracle {

using Float50 = boost::multiprecision::cpp_bin_float_50;

/// Truncated Taylor polynomial of order 3 in Dim variables: f(x0 + d) = sum_a c[a] d^a
/// (coefficients not divided by a!; D^a f(x0) = a! c[a]).
template <int Dim>
struct Jet {
  static constexpr int order = 3;
  static constexpr int n = n_taylor_terms(Dim, order);
  std::array<Float50, n> c{};

  static const std::vector<MultiIndex<Dim>>& basis() {
    static const auto b = taylor_basis<Dim>(order);
    return b;
  }
  /// Pairs (p, q) with basis[p] + basis[q] = basis[a], for every a.
  static const std::vector<std::vector<std::pair<int, int>>>& products() {
    static const auto table = [] {
      std::vector<std::vector<std::pair<int, int>>> t(n);
      const auto& b = basis();
      for (int p = 0; p < n; ++p)
        for (int q = 0; q < n; ++q) {
          MultiIndex<Dim> s{};
          for (int k = 0; k < Dim; ++k) s[k] = b[p][k] + b[q][k];
          if (degree<Dim>(s) <= order) t[canonical_position<Dim>(s)].push_back({p, q});
        }
      return t;
    }();
    return table;
  }
  static Jet constant(const Float50& v) {
    Jet j;
    j.c[0] = v;
    return j;
  }
  static Jet variable(int axis, const Float50& x0) {
    Jet j;
    j.c[0] = x0;
    j.c[1 + axis] = 1;
    return j;
  }
  Jet operator+(const Jet& o) const {
    Jet r;
    for (int a = 0; a < n; ++a) r.c[a] = c[a] + o.c[a];
    return r;
  }
  Jet operator-(const Jet& o) const {
    Jet r;
    for (int a = 0; a < n; ++a) r.c[a] = c[a] - o.c[a];
    return r;
  }
  Jet operator*(const Jet& o) const {
    Jet r;
    const auto& t = products();
    for (int a = 0; a < n; ++a)
      for (const auto& [p, q] : t[a]) r.c[a] += c[p] * o.c[q];
    return r;
  }
  Jet operator*(const Float50& s) const {
    Jet r;
    for (int a = 0; a < n; ++a) r.c[a] = c[a] * s;
    return r;
  }
  /// sqrt(u) = sqrt(u0) (1 + e/2 - e^2/8 + e^3/16), e = (u - u0)/u0; needs u0 > 0.
  Jet sqrt() const {
    if (!(c[0] > 0)) throw std::logic_error("jet sqrt at a non-positive point");
    Jet e = *this * (Float50(1) / c[0]);
    e.c[0] = 0;
    const Jet e2 = e * e, e3 = e2 * e;
    Jet s = constant(1) + e * Float50(0.5) - e2 * Float50(0.125) + e3 * Float50(0.0625);
    return s * boost::multiprecision::sqrt(c[0]);
  }
  /// D^a f(x0) for the multi-index at canonical position a.
  Float50 derivative(int a) const { return c[a] * Float50(factorial<Dim>(basis()[a])); }
};

/// A kernel profile written independently of the library: its pieces as functions of a jet q.
struct TwinKernel {
  std::string name;
  int support = 2;
  int smoothness = 2;
  std::vector<Float50> knots;  ///< piece boundaries, ascending, last = support
  /// Profile on the piece containing q0, evaluated on a jet (any dimension via templates below).
  std::function<Float50(int, const Float50&)> scalar_profile;  ///< (dim, q) -> w(q), for quadrature
};

/// w(q) for the named kernel, evaluated on any ring-like type T (Float50 or Jet<D>), on the piece
/// selected by the numeric value q0. dim selects the Wendland form (1D differs).
template <typename T>
T twin_profile(const std::string& kernel, int dim, const T& q, const Float50& q0) {
  const auto one = [&](const Float50& v) {
    if constexpr (std::is_same_v<T, Float50>) return v;
    else return T::constant(v);
  };
  const auto pow = [&](const T& x, int e) {
    T r = one(1);
    for (int k = 0; k < e; ++k) r = r * x;
    return r;
  };
  if (kernel == "cubic") {
    if (q0 < 1) return one(Float50(2) / 3) - q * q + q * q * q * Float50(0.5);
    if (q0 < 2) return pow(one(2) - q, 3) * (Float50(1) / 6);
    return one(0);
  }
  if (kernel == "quintic") {
    T r = one(0);
    if (q0 < 3) r = r + pow(one(3) - q, 5);
    if (q0 < 2) r = r - pow(one(2) - q, 5) * Float50(6);
    if (q0 < 1) r = r + pow(one(1) - q, 5) * Float50(15);
    return r;
  }
  if (q0 >= 2) return one(0);
  const T s = q * Float50(0.5), t = one(1) - s;
  if (kernel == "wendland-c2")
    return dim == 1 ? pow(t, 3) * (one(1) + s * Float50(3)) : pow(t, 4) * (one(1) + s * Float50(4));
  if (kernel == "wendland-c4")
    return dim == 1 ? pow(t, 5) * (one(1) + s * Float50(5) + s * s * Float50(8))
                    : pow(t, 6) * (one(1) + s * Float50(6) + s * s * (Float50(35) / 3));
  throw std::logic_error("twin: unknown kernel " + kernel);
}

inline int twin_support(const std::string& kernel) { return kernel == "quintic" ? 3 : 2; }
inline std::vector<Float50> twin_knots(const std::string& kernel) {
  if (kernel == "cubic") return {0, 1, 2};
  if (kernel == "quintic") return {0, 1, 2, 3};
  return {0, 2};
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), in Float50.
inline void gauss_legendre(int n, std::vector<Float50>& x, std::vector<Float50>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  const Float50 pi = boost::math::constants::pi<Float50>();
  for (int i = 0; i < n; ++i) {
    Float50 z = boost::multiprecision::cos(pi * (Float50(i) + Float50(0.75)) / (Float50(n) + Float50(0.5)));
    Float50 dp = 0;
    for (int it = 0; it < 100; ++it) {
      Float50 p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const Float50 p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const Float50 dz = p1 / dp;
      z -= dz;
      if (boost::multiprecision::abs(dz) < Float50("1e-48")) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

/// Integral over [a, b] of g by n-point Gauss-Legendre.
template <typename G>
Float50 integrate(const G& g, const Float50& a, const Float50& b, int n = 12) {
  std::vector<Float50> x, w;
  gauss_legendre(n, x, w);
  Float50 s = 0;
  for (int i = 0; i < n; ++i) s += w[i] * g((a + b) / 2 + (b - a) / 2 * x[i]);
  return s * (b - a) / 2;
}

/// alpha_d h^d by quadrature: 1 / (S_d int_0^kappa w(q) q^(d-1) dq), S = 2, 2 pi, 4 pi.
inline Float50 twin_normalisation(const std::string& kernel, int dim) {
  static std::map<std::pair<std::string, int>, Float50> cache;
  if (const auto it = cache.find({kernel, dim}); it != cache.end()) return it->second;
  const auto knots = twin_knots(kernel);
  Float50 integral = 0;
  for (std::size_t p = 0; p + 1 < knots.size(); ++p)
    integral += integrate(
        [&](const Float50& q) {
          Float50 v = twin_profile<Float50>(kernel, dim, q, q);
          for (int k = 1; k < dim; ++k) v *= q;
          return v;
        },
        knots[p], knots[p + 1]);
  const Float50 pi = boost::math::constants::pi<Float50>();
  const Float50 sphere = dim == 1 ? Float50(2) : dim == 2 ? 2 * pi : 4 * pi;
  return cache[{kernel, dim}] = 1 / (sphere * integral);
}

/// Physical derivatives D^t W(r, h) for all |t| <= 3 (canonical order), w.r.t. r, by jets.
/// At r = 0: value, zero gradient, Hessian w''(0)/h^2 delta_ab (radial symmetry), zero third
/// derivatives (the symmetric limit).
template <int Dim>
std::array<Float50, Jet<Dim>::n> twin_kernel_derivatives(const std::string& kernel, const std::array<Float50, Dim>& r,
                                                      const Float50& h, const Float50& norm) {
  std::array<Float50, Jet<Dim>::n> out{};
  Float50 r2 = 0;
  for (int k = 0; k < Dim; ++k) r2 += r[k] * r[k];
  const Float50 scale = norm / boost::multiprecision::pow(h, Dim);
  const int kappa = twin_support(kernel);
  if (!(r2 < Float50(kappa) * kappa * h * h)) return out;
  const auto& basis = Jet<Dim>::basis();
  if (r2 == 0) {
    const Jet<1> q = Jet<1>::variable(0, Float50(0));
    const Jet<1> w = twin_profile<Jet<1>>(kernel, Dim, q, Float50(0));
    out[0] = scale * w.derivative(0);
    const Float50 w2 = w.derivative(2);  // d^2 w / dq^2 at 0+
    for (int a = 0; a < Jet<Dim>::n; ++a) {
      const auto& m = basis[a];
      if (degree<Dim>(m) != 2) continue;
      for (int k = 0; k < Dim; ++k)
        if (m[k] == 2) out[a] = scale * w2 / (h * h);
    }
    return out;
  }
  Jet<Dim> s = Jet<Dim>::constant(0);
  for (int k = 0; k < Dim; ++k) {
    const Jet<Dim> x = Jet<Dim>::variable(k, r[k]);
    s = s + x * x;
  }
  const Jet<Dim> q = s.sqrt() * (Float50(1) / h);
  const Jet<Dim> w = twin_profile<Jet<Dim>>(kernel, Dim, q, q.c[0]);
  for (int a = 0; a < Jet<Dim>::n; ++a) out[a] = scale * w.derivative(a);
  return out;
}

/// Solves A x = b (n x n, row-major) by Gaussian elimination with partial pivoting; returns
/// false if a pivot is exactly zero.
inline bool gauss_solve(std::vector<Float50> a, std::vector<Float50> b, int n, int n_rhs, std::vector<Float50>& x) {
  for (int col = 0; col < n; ++col) {
    int piv = col;
    for (int r = col + 1; r < n; ++r)
      if (boost::multiprecision::abs(a[r * n + col]) > boost::multiprecision::abs(a[piv * n + col])) piv = r;
    if (a[piv * n + col] == 0) return false;
    if (piv != col) {
      for (int k = 0; k < n; ++k) std::swap(a[col * n + k], a[piv * n + k]);
      for (int k = 0; k < n_rhs; ++k) std::swap(b[col * n_rhs + k], b[piv * n_rhs + k]);
    }
    for (int r = col + 1; r < n; ++r) {
      const Float50 f = a[r * n + col] / a[col * n + col];
      if (f == 0) continue;
      for (int k = col; k < n; ++k) a[r * n + k] -= f * a[col * n + k];
      for (int k = 0; k < n_rhs; ++k) b[r * n_rhs + k] -= f * b[col * n_rhs + k];
    }
  }
  x.assign(static_cast<std::size_t>(n) * n_rhs, 0);
  for (int r = n - 1; r >= 0; --r)
    for (int k = 0; k < n_rhs; ++k) {
      Float50 s = b[r * n_rhs + k];
      for (int c = r + 1; c < n; ++c) s -= a[r * n + c] * x[c * n_rhs + k];
      x[r * n_rhs + k] = s / a[r * n + r];
    }
  return true;
}

/// The twin's particle set (exact copies of the library's long double inputs).
template <int Dim>
struct TwinParticles {
  std::vector<std::array<Float50, Dim>> x;
  std::vector<Float50> volume;
  std::vector<int> side;
  std::vector<Float50> f;
  std::vector<std::array<Float50, Dim>> prior;  ///< DSPH prior gradient
  std::vector<Float50> h;                       ///< per-particle smoothing lengths (twin_stencil_variable)
};

/// One particle's twin result: estimates of the scheme's outputs and, per output, the scale
/// sum_j |phi_j^a g_j| of the sum that produced it (the natural scale of round-off).
struct TwinResult {
  bool singular = false;
  std::vector<Float50> value;
  std::vector<Float50> scale;
};

/// The neighbourhood of particle i with its kernel derivatives (brute force, |r| < kappa h).
template <int Dim>
struct TwinStencil {
  struct Entry {
    std::size_t j;
    std::array<Float50, Dim> r;
    std::array<Float50, Jet<Dim>::n> dw;
    bool same;
  };
  std::size_t i;
  std::vector<Entry> nb;
};

/// x_j - x_i, exactly (Float50 holds the difference of two long doubles), and its squared norm.
template <int Dim>
std::array<Float50, Dim> twin_offset(const TwinParticles<Dim>& p, std::size_t i, std::size_t j) {
  std::array<Float50, Dim> r;
  for (int k = 0; k < Dim; ++k) r[k] = p.x[j][k] - p.x[i][k];
  return r;
}
template <int Dim>
Float50 twin_norm2(const std::array<Float50, Dim>& r) {
  Float50 r2 = 0;
  for (int k = 0; k < Dim; ++k) r2 += r[k] * r[k];
  return r2;
}

template <int Dim>
TwinStencil<Dim> twin_stencil(const std::string& kernel, const TwinParticles<Dim>& p, const Float50& h, std::size_t i) {
  const Float50 norm = twin_normalisation(kernel, Dim);
  const int kappa = twin_support(kernel);
  TwinStencil<Dim> st;
  st.i = i;
  for (std::size_t j = 0; j < p.x.size(); ++j) {
    const auto r = twin_offset<Dim>(p, i, j);
    const Float50 r2 = twin_norm2<Dim>(r);
    if (!(r2 < Float50(kappa) * kappa * h * h)) continue;
    st.nb.push_back({j, r, twin_kernel_derivatives<Dim>(kernel, r, h, norm), p.side[j] == p.side[i]});
  }
  return st;
}

/// The neighbourhood of particle i with per-particle smoothing lengths p.h and a pair kernel
/// rule (mfv/core/smoothing.hpp), from the definitions: the pair kernel is W(r, H) with H = h_i
/// (gather), h_j (scatter), (h_i + h_j) / 2 (mean), or the mean of W(r, h_i) and W(r, h_j)
/// (average), each by jets at H; j belongs where that kernel's support holds it, |r| < kappa H
/// (average: the larger H). Nothing of the library's rescaling into h_i's frame is shared.
template <int Dim>
TwinStencil<Dim> twin_stencil_variable(const std::string& kernel, const TwinParticles<Dim>& p, const std::string& mode,
                                       std::size_t i) {
  const Float50 norm = twin_normalisation(kernel, Dim);
  const int kappa = twin_support(kernel);
  TwinStencil<Dim> st;
  st.i = i;
  for (std::size_t j = 0; j < p.x.size(); ++j) {
    const auto r = twin_offset<Dim>(p, i, j);
    const Float50 r2 = twin_norm2<Dim>(r);
    const Float50 hi = p.h[i], hj = p.h[j];
    const Float50 H = mode == "gather" ? hi : mode == "scatter" ? hj : mode == "mean" ? (hi + hj) / 2 : (hi > hj ? hi : hj);
    if (!(r2 < Float50(kappa) * kappa * H * H)) continue;
    std::array<Float50, Jet<Dim>::n> dw;
    if (mode == "average") {
      const auto a = twin_kernel_derivatives<Dim>(kernel, r, hi, norm), b = twin_kernel_derivatives<Dim>(kernel, r, hj, norm);
      for (int t = 0; t < Jet<Dim>::n; ++t) dw[t] = (a[t] + b[t]) / 2;
    } else {
      dw = twin_kernel_derivatives<Dim>(kernel, r, H, norm);
    }
    st.nb.push_back({j, r, dw, p.side[j] == p.side[i]});
  }
  return st;
}

/// The monomial (r)^a / a! of basis position a.
template <int Dim>
Float50 twin_monomial(int a, const std::array<Float50, Dim>& r) {
  const auto& basis = Jet<Dim>::basis();
  Float50 v = 1;
  for (int k = 0; k < Dim; ++k)
    for (int e = 0; e < basis[a][k]; ++e) v *= r[k];
  return v / factorial<Dim>(basis[a]);
}

/// The generic moment solve over the stencil's entries k with use[k]: the weights phi of the
/// tests (derivative-table positions `tests`) that reproduce the unknowns (basis positions
/// `unk`), sum_k phi_c,k V_k dW_t(r_k) m_unk(r_k) = delta; val[c] = sum_k phi_c,k g[k] and its scale
/// scl[c] = sum_k |phi_c,k g[k]|. False when the system is singular (val and scl untouched).
template <int Dim>
bool twin_moment_solve(const TwinStencil<Dim>& st, const TwinParticles<Dim>& p, const std::vector<int>& tests,
                       const std::vector<int>& unk, const std::vector<Float50>& g, const std::vector<bool>& use,
                       std::vector<Float50>& val, std::vector<Float50>& scl) {
  const auto& nb = st.nb;
  const int n = static_cast<int>(unk.size());
  const int m = static_cast<int>(nb.size());
  std::vector<Float50> a(static_cast<std::size_t>(n) * n, 0), pm(static_cast<std::size_t>(n) * m, 0);
  for (int k = 0; k < m; ++k) {
    if (!use[k]) continue;
    for (int t = 0; t < n; ++t) {
      const Float50 pv = p.volume[nb[k].j] * nb[k].dw[tests[t]];
      pm[t * m + k] = pv;
      for (int c = 0; c < n; ++c) a[t * n + c] += pv * twin_monomial<Dim>(unk[c], nb[k].r);
    }
  }
  std::vector<Float50> phi;
  if (!gauss_solve(a, pm, n, m, phi)) return false;
  val.assign(n, 0);
  scl.assign(n, 0);
  for (int c = 0; c < n; ++c)
    for (int k = 0; k < m; ++k) {
      val[c] += phi[c * m + k] * g[k];
      scl[c] += boost::multiprecision::abs(phi[c * m + k] * g[k]);
    }
  return true;
}

/// sph by its definition: value sum V W f, gradient -sum V (f_j - f_i) grad W, each with its
/// scale (the sum of the absolute terms). diff[k] = f_j - f_i, g[k] = f_j.
template <int Dim>
void twin_sph(const TwinStencil<Dim>& st, const TwinParticles<Dim>& p, const std::vector<Float50>& g,
              const std::vector<Float50>& diff, TwinResult& res) {
  const auto& nb = st.nb;
  Float50 val = 0, sc = 0;
  std::array<Float50, Dim> grad{}, gsc{};
  for (std::size_t k = 0; k < nb.size(); ++k) {
    const Float50 vw = p.volume[nb[k].j] * nb[k].dw[0] * g[k];
    val += vw;
    sc += boost::multiprecision::abs(vw);
    for (int a = 0; a < Dim; ++a) {
      const Float50 t = -p.volume[nb[k].j] * diff[k] * nb[k].dw[1 + a];
      grad[a] += t;
      gsc[a] += boost::multiprecision::abs(t);
    }
  }
  res.value.push_back(val);
  res.scale.push_back(sc);
  for (int a = 0; a < Dim; ++a) {
    res.value.push_back(grad[a]);
    res.scale.push_back(gsc[a]);
  }
}

/// Shepard's value from the values gv, then cspm's gradient from the differences gd, over the
/// entries with use[k]; appended to res. False when either system is singular.
template <int Dim>
bool twin_shepard_then_cspm(const TwinStencil<Dim>& st, const TwinParticles<Dim>& p, const std::vector<Float50>& gv,
                            const std::vector<Float50>& gd, const std::vector<bool>& use, TwinResult& res) {
  std::vector<int> grad_tests, grad_unk;
  for (int a = 0; a < Dim; ++a) {
    grad_tests.push_back(1 + a);
    grad_unk.push_back(1 + a);
  }
  std::vector<Float50> v, s;
  if (!twin_moment_solve(st, p, {0}, {0}, gv, use, v, s)) return false;
  res.value.push_back(v[0]);
  res.scale.push_back(s[0]);
  if (!twin_moment_solve(st, p, grad_tests, grad_unk, gd, use, v, s)) return false;
  for (int a = 0; a < Dim; ++a) {
    res.value.push_back(v[a]);
    res.scale.push_back(s[a]);
  }
  return true;
}

/// grad_i W_ij (the jets are derivatives with respect to r = x_j - x_i) and x_ij = x_i - x_j.
template <int Dim>
std::array<Float50, Dim> twin_grad_i(const typename TwinStencil<Dim>::Entry& e) {
  std::array<Float50, Dim> g;
  for (int a = 0; a < Dim; ++a) g[a] = -e.dw[1 + a];
  return g;
}

/// The pair forms by their formulas: brookshaw, morris (eta = 0.1 h), the sph Laplacian
/// ("sph-laplacian") and sph-sym; each output with the sum of its absolute terms.
template <int Dim>
bool twin_pair(const std::string& scheme, const TwinStencil<Dim>& st, const TwinParticles<Dim>& p, const Float50& h,
               TwinResult& res) {
  const Float50 fi = p.f[st.i];
  if (scheme == "brookshaw" || scheme == "morris") {
    const Float50 eta2 = scheme == "morris" ? h * h / 100 : Float50(0);
    Float50 lap = 0, sc = 0;
    for (const auto& e : st.nb) {
      if (e.j == st.i) continue;
      const auto g = twin_grad_i<Dim>(e);
      Float50 xg = 0, r2 = 0;
      for (int a = 0; a < Dim; ++a) {
        xg += -e.r[a] * g[a];
        r2 += e.r[a] * e.r[a];
      }
      const Float50 t = 2 * p.volume[e.j] * (fi - p.f[e.j]) * xg / (r2 + eta2);
      lap += t;
      sc += boost::multiprecision::abs(t);
    }
    res.value.push_back(lap);
    res.scale.push_back(sc);
    return true;
  }
  if (scheme == "sph-laplacian") {
    Float50 lap = 0, sc = 0;
    for (const auto& e : st.nb) {
      if (e.j == st.i) continue;
      Float50 lw = 0;
      for (int c = 0; c < Dim; ++c) lw += e.dw[canonical_position<Dim>(axis_index<Dim>(c, 2))];
      const Float50 t = p.volume[e.j] * (p.f[e.j] - fi) * lw;
      lap += t;
      sc += boost::multiprecision::abs(t);
    }
    res.value.push_back(lap);
    res.scale.push_back(sc);
    return true;
  }
  if (scheme == "sph-sym") {
    std::array<Float50, Dim> grad{}, gsc{};
    for (const auto& e : st.nb) {
      if (e.j == st.i) continue;
      const auto g = twin_grad_i<Dim>(e);
      for (int a = 0; a < Dim; ++a) {
        const Float50 t = p.volume[e.j] * (fi + p.f[e.j]) * g[a];
        grad[a] += t;
        gsc[a] += boost::multiprecision::abs(t);
      }
    }
    for (int a = 0; a < Dim; ++a) {
      res.value.push_back(grad[a]);
      res.scale.push_back(gsc[a]);
    }
    return true;
  }
  return false;
}

/// Fatehi & Manzari (2011) as its published implementations assemble it (thermal_iwf's
/// nmfs.c, sympler's PCa2ndSPHDerivCorr): with x = x_ij, e = x / r and grad = grad_i W_ij,
///   B = -(sum V grad (x) x)^-1, g = sum V (f_j - f_i) B grad,
///   A^abk = sum V e^a e^b grad^k, C^lcd = sum V x^l x^c grad^d, E^abcd = sum V e^a e^b x^c grad^d,
///   Bhat^ab (E^abcd + A^abk B^kl C^lcd) = -delta^cd for symmetric Bhat (eq. 40),
///   L = Bhat : sum 2 V e (x) grad [(f_i - f_j) / r - e . g].
/// False (singular) when a system has a zero pivot.
template <int Dim>
bool twin_fatehi_manzari(const TwinStencil<Dim>& st, const TwinParticles<Dim>& p, TwinResult& res) {
  using boost::multiprecision::abs;
  const Float50 fi = p.f[st.i];
  std::vector<Float50> m(Dim * Dim, 0);
  Float50 a3[Dim][Dim][Dim] = {}, c3[Dim][Dim][Dim] = {}, e4[Dim][Dim][Dim][Dim] = {};
  for (const auto& n : st.nb) {
    if (n.j == st.i) continue;
    const auto g = twin_grad_i<Dim>(n);
    std::array<Float50, Dim> x, e;
    Float50 r2 = 0;
    for (int a = 0; a < Dim; ++a) {
      x[a] = -n.r[a];
      r2 += x[a] * x[a];
    }
    const Float50 r = boost::multiprecision::sqrt(r2), v = p.volume[n.j];
    for (int a = 0; a < Dim; ++a) e[a] = x[a] / r;
    for (int b = 0; b < Dim; ++b)
      for (int c = 0; c < Dim; ++c) m[b * Dim + c] += v * g[b] * x[c];
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b)
        for (int c = 0; c < Dim; ++c) {
          a3[a][b][c] += v * e[a] * e[b] * g[c];
          c3[a][b][c] += v * x[a] * x[b] * g[c];
          for (int d = 0; d < Dim; ++d) e4[a][b][c][d] += v * e[a] * e[b] * x[c] * g[d];
        }
  }
  // B = -M^-1 (columns of the identity as right-hand sides).
  std::vector<Float50> id(Dim * Dim, 0), minv;
  for (int a = 0; a < Dim; ++a) id[a * Dim + a] = 1;
  if (!gauss_solve(m, id, Dim, Dim, minv)) return false;
  Float50 bm[Dim][Dim];
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) bm[a][b] = -minv[a * Dim + b];
  std::array<Float50, Dim> grad{};
  for (const auto& n : st.nb) {
    if (n.j == st.i) continue;
    const auto g = twin_grad_i<Dim>(n);
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) grad[a] += p.volume[n.j] * (p.f[n.j] - fi) * bm[a][b] * g[b];
  }
  // F = E + A.B.C; the symmetric unknowns and equations in the order (a, b), a <= b.
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < Dim; ++a)
    for (int b = a; b < Dim; ++b) pairs.push_back({a, b});
  const int ns = static_cast<int>(pairs.size());
  const auto f4 = [&](int a, int b, int c, int d) {
    Float50 s = e4[a][b][c][d];
    for (int k = 0; k < Dim; ++k)
      for (int l = 0; l < Dim; ++l) s += a3[a][b][k] * bm[k][l] * c3[l][c][d];
    return s;
  };
  std::vector<Float50> sys(ns * ns, 0), rhs(ns, 0), bhat;
  for (int q = 0; q < ns; ++q) {
    const auto [c, d] = pairs[q];
    rhs[q] = c == d ? Float50(-1) : Float50(0);
    for (int u = 0; u < ns; ++u) {
      const auto [a, b] = pairs[u];
      sys[q * ns + u] = a == b ? f4(a, a, c, d) : f4(a, b, c, d) + f4(b, a, c, d);
    }
  }
  if (!gauss_solve(sys, rhs, ns, 1, bhat)) return false;
  Float50 bh[Dim][Dim];
  for (int u = 0; u < ns; ++u) bh[pairs[u].first][pairs[u].second] = bh[pairs[u].second][pairs[u].first] = bhat[u];
  Float50 lap = 0, sc = 0;
  for (const auto& n : st.nb) {
    if (n.j == st.i) continue;
    const auto g = twin_grad_i<Dim>(n);
    std::array<Float50, Dim> x, e;
    Float50 r2 = 0;
    for (int a = 0; a < Dim; ++a) {
      x[a] = -n.r[a];
      r2 += x[a] * x[a];
    }
    const Float50 r = boost::multiprecision::sqrt(r2);
    Float50 eg = 0;
    for (int a = 0; a < Dim; ++a) {
      e[a] = x[a] / r;
      eg += e[a] * grad[a];
    }
    const Float50 bracket = (fi - p.f[n.j]) / r - eg;
    Float50 ebg = 0;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) ebg += bh[a][b] * e[a] * g[b];
    const Float50 t = 2 * p.volume[n.j] * ebg * bracket;
    lap += t;
    sc += abs(t);
  }
  res.value.push_back(lap);
  res.scale.push_back(sc);
  return true;
}

/// Evaluates a built-in scheme by its definition (docs/mathematics.md, "Schemes") at the
/// stencil's particle.
template <int Dim>
TwinResult twin_evaluate(const std::string& scheme, const TwinStencil<Dim>& st, const TwinParticles<Dim>& p, const Float50& h) {
  const std::size_t i = st.i;
  const auto& nb = st.nb;
  TwinResult res;
  if (twin_pair<Dim>(scheme, st, p, h, res)) return res;
  if (scheme == "fatehi-manzari") {
    res.singular = !twin_fatehi_manzari<Dim>(st, p, res);
    return res;
  }
  const std::size_t m = nb.size();
  std::vector<Float50> g(m);
  std::vector<bool> all(m, true), same(m);
  for (std::size_t k = 0; k < m; ++k) {
    g[k] = p.f[nb[k].j];
    same[k] = nb[k].same;
  }
  const Float50 fi = p.f[i];
  std::vector<Float50> diff(m);
  for (std::size_t k = 0; k < m; ++k) diff[k] = g[k] - fi;
  if (scheme == "sph") {
    twin_sph(st, p, g, diff, res);
  } else if (scheme == "shepard") {
    std::vector<Float50> v, s;
    res.singular = !twin_moment_solve(st, p, {0}, {0}, g, all, v, s);
    if (!res.singular) {
      res.value.push_back(v[0]);
      res.scale.push_back(s[0]);
    }
  } else if (scheme == "cspm") {
    res.singular = !twin_shepard_then_cspm(st, p, g, diff, all, res);
  } else if (scheme == "dsph-fixed") {
    res.singular = !twin_shepard_then_cspm(st, p, g, diff, same, res);
  } else if (scheme == "dsph") {
    std::vector<Float50> gv(m), gd(m);
    for (std::size_t k = 0; k < m; ++k) {
      gv[k] = same[k] ? g[k] : fi;
      Float50 dot = 0;
      for (int a = 0; a < Dim; ++a) dot += nb[k].r[a] * p.prior[i][a];
      gd[k] = same[k] ? diff[k] : dot;
    }
    res.singular = !twin_shepard_then_cspm(st, p, gv, gd, all, res);
  } else {
    const bool rd = scheme.rfind("rdsph", 0) == 0;
    const int order = scheme.back() - '0';
    std::vector<int> idx;
    for (int a = 0; a < n_taylor_terms(Dim, order); ++a) idx.push_back(a);
    std::vector<Float50> v, s;
    res.singular = !twin_moment_solve(st, p, idx, idx, g, rd ? same : all, v, s);
    if (!res.singular) {
      res.value = v;
      res.scale = s;
    }
  }
  return res;
}

}  // namespace mfv::oracle
