#include "mfv/quadrature/continuous.hpp"

#include "mfv/core/error.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace mfv::quadrature {

namespace {


template <int Dim>
using TableFn = void (*)(const Vec<Dim, double>&, int, std::span<double>);

template <int Dim>
TableFn<Dim> table_of(const Kernel& k) {
  return k.visit([](auto p) -> TableFn<Dim> { return &kernels::derivative_table<decltype(p), Dim, double>; });
}

/// The roots of g on [a, b]: g scanned at n + 1 equidistant points, each sign change bisected
/// until its bracket is within 4 eps (|end| + scale); push(root) for each, in order.
template <typename G, typename Push>
void scan_roots(const G& g, double a, double b, int n, double scale, const Push& push) {
  double t0 = a, g0 = g(a);
  for (int k = 1; k <= n; ++k) {
    const double t1 = a + (b - a) * k / n, g1 = g(t1);
    if ((g0 < 0) != (g1 < 0)) {
      double lo = t0, hi = t1;
      const bool rising = g0 < 0;
      for (int it = 0; it < 200 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * (std::fabs(hi) + scale); ++it) {
        const double m = (lo + hi) / 2;
        ((g(m) < 0) == rising ? lo : hi) = m;
      }
      push((lo + hi) / 2);
    }
    t0 = t1;
    g0 = g1;
  }
}

/// The pair kernel at x of a smoothing field (SmoothingField): its derivative table in h(x)'s
/// frame, as the discrete stencils store it (mfv/schemes/stencil.hpp: the table at (y - x) / H
/// times (h(x) / H)^(Dim + |t|), average the half sum with gather's), how far its support
/// reaches, and where it is not smooth: fixed radii (gather's knots) and each ray's own.
template <int Dim>
struct PairKernel {
  TableFn<Dim> table = nullptr;
  double h = 0;  ///< h(x)
  HMode mode = HMode::gather;
  const SmoothingField<Dim>* field = nullptr;
  Vec<Dim, double> x;
  double radius = 0;           ///< the support's reach
  std::vector<double> knots;   ///< radii where the kernel is not smooth on every ray
  std::vector<double> edges;   ///< the knots and the support, in units of the pair's H (per-ray knots)
  mutable bool non_positive_h = false;  ///< the field was not positive somewhere in the support

  /// The table of every term up to `order` at offset r = y - x.
  void operator()(const Vec<Dim, double>& r, int order, std::span<double> psi) const {
    const Vec<Dim, double> rho = r / h;
    if (mode == HMode::gather) {
      table(rho, order, psi);
      return;
    }
    const double H = pair_h(field->h(Vec<Dim, double>(x + r)));
    double other[20];  // at most C(3 + 3, 3) = 20 terms
    const auto n = static_cast<std::size_t>(n_taylor_terms(Dim, order));
    if (!(H > 0) || !std::isfinite(H)) {
      // Not thrown from inside GSL's callbacks: recorded, and refused after the integration.
      non_positive_h = true;
      std::fill(psi.begin(), psi.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
      return;
    }
    table(Vec<Dim, double>(r / H), order, std::span<double>(other, n));
    const double ratio = h / H;
    double power = 1;
    for (int a = 0; a < Dim; ++a) power *= ratio;
    for (int p = 0, t = 0; p <= order; ++p, power *= ratio)
      for (; t < n_taylor_terms(Dim, p); ++t) other[t] *= power;
    if (mode == HMode::average) {
      table(rho, order, psi);
      for (std::size_t t = 0; t < n; ++t) psi[t] = (psi[t] + other[t]) / 2;
    } else {
      std::copy_n(other, n, psi.begin());
    }
  }

  /// The pair's H from h(y): scatter and average h(y), mean (h(x) + h(y)) / 2.
  double pair_h(double hy) const { return mode == HMode::mean ? (h + hy) / 2 : hy; }

  /// Each ray's radii where |r| = q H(r) for the edges q (the roots of |r| - q H, scanned at
  /// kSupportScan points and bisected), and where it crosses the field's breaks.
  RayKnots<Dim> ray_knots() const {
    if (mode == HMode::gather) return {};
    return [this](const Vec<Dim, double>& e, double rmax, std::vector<double>& radii) {
      for (const double q : edges)
        scan_roots([&](double r) { return r - q * pair_h(field->h(Vec<Dim, double>(x + r * e))); }, 0, rmax, kSupportScan, 0,
                   [&](double r) { radii.push_back(r); });
      for (const auto& [axis, c] : field->breaks)
        if (e[axis] != 0) radii.push_back((c - x[axis]) / e[axis]);
    };
  }

  /// The kinks (quadrature::Kinks): each ray's radii, and in 2D the points where an edge
  /// |y - x| = q H meets a box edge or a break line of the field (H from either side of a break),
  /// scanned along each line within the reach (4 kSupportScan points) and bisected.
  Kinks<Dim> kinks(const Domain<Dim>& domain) const {
    Kinks<Dim> k;
    k.along_rays = ray_knots();
    if constexpr (Dim == 2) {
      if (mode == HMode::gather) return k;
      struct Line {
        int axis;
        double c;
        double side;  // 0: a box edge; -1, +1: H from below or above a break
      };
      std::vector<Line> lines;
      for (int a = 0; a < 2; ++a)
        for (const double c : {domain.lo[a], domain.hi[a]}) lines.push_back({a, c, 0});
      for (const auto& [axis, c] : field->breaks)
        for (const double side : {-1.0, 1.0}) lines.push_back({axis, c, side});
      // Where two lines cross (a break meeting a box edge or another break): a corner of the region.
      for (const Line& u : lines)
        for (const Line& v : lines)
          if (u.axis == 0 && v.axis == 1 && u.side >= 0 && v.side >= 0) {
            const Vec<2, double> y(u.c, v.c);
            if ((y - x).norm() < radius) k.directions.push_back(y);
          }
      for (const Line& l : lines) {
        if (std::fabs(l.c - x[l.axis]) >= radius) continue;
        const int o = 1 - l.axis;
        const double t0 = std::max(domain.lo[o], x[o] - radius), t1 = std::min(domain.hi[o], x[o] + radius);
        const double nudge = 1e-9 * radius;
        const auto at = [&](double t) {
          Vec<2, double> y;
          y[l.axis] = l.c;
          y[o] = t;
          return y;
        };
        for (const double q : edges) {
          const auto gap = [&](double t) {
            const Vec<2, double> y = at(t);
            Vec<2, double> hy = y;
            hy[l.axis] += l.side * nudge;
            return (y - x).norm() - q * pair_h(field->h(hy));
          };
          scan_roots(gap, t0, t1, 4 * kSupportScan, radius, [&](double t) { k.directions.push_back(at(t)); });
        }
      }
    }
    return k;
  }
};

template <int Dim>
PairKernel<Dim> pair_kernel(const Kernel& kernel, const SmoothingField<Dim>& field, const Vec<Dim, double>& x,
                            std::optional<double> h_of_x) {
  PairKernel<Dim> p;
  p.table = table_of<Dim>(kernel);
  p.h = h_of_x ? *h_of_x : field.h(x);
  if (!(p.h > 0) || !std::isfinite(p.h)) throw InputError("continuous form: h must be positive");
  p.mode = field.mode;
  p.field = &field;
  p.x = x;
  const double kappa = kernel.support();
  if (p.mode == HMode::gather || p.mode == HMode::average)
    for (const int q : kernel.knots()) p.knots.push_back(q * p.h);
  p.radius = kappa * p.h;
  if (p.mode == HMode::gather) return p;
  if (p.mode == HMode::average) p.knots.push_back(p.radius);
  for (const int q : kernel.knots()) p.edges.push_back(q);
  p.edges.push_back(kappa);
  // The reach: R = kappa max(h(x), H over the box of half-width R), to its fixed point.
  // It converges from below; a margin of 1% covers the last steps (the reach only bounds the
  // integration ball: the integrand vanishes beyond the support).
  for (int it = 0;; ++it) {
    const Vec<Dim, double> half = Vec<Dim, double>::Constant(p.radius);
    const double next = kappa * std::max(p.h, p.pair_h(field.bound(Vec<Dim, double>(x - half), Vec<Dim, double>(x + half))));
    if (!(next > p.radius * (1 + 1e-9))) break;
    if (it == 1000 || !std::isfinite(next))
      throw InputError("continuous form: the smoothing length grows faster than its support around the point (kappa |grad h| >= 1)");
    p.radius = next;
  }
  p.radius *= 1.01;
  return p;
}

struct SchemeName {
  std::string family;  // sph, shepard, cspm, dsph, dsph-fixed, rsph, rdsph
  int order = 1;
};

const char* const kPairForms[] = {"sph-sym", "brookshaw", "morris", "sph-laplacian", "fatehi-manzari"};

SchemeName parse(const std::string& s) {
  for (const char* f : {"sph", "shepard", "cspm", "dsph", "dsph-fixed"})
    if (s == f) return {s, 1};
  for (const char* f : kPairForms)
    if (s == f) return {s, s == "sph-laplacian" ? 2 : 1};
  for (const std::string f : {"rsph", "rdsph"})
    for (int k = 1; k <= max_kernel_derivative_order; ++k)
      if (s == f + std::to_string(k)) return {f, k};
  throw InputError("continuous form: unknown scheme '" + s + "'");
}

using Mat = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

/// Solves A y = b with full pivoting; cond (1-norm, exact) and the propagated error
/// |A^-1| (|db| + |dA| |y|).
struct Solve {
  VecX y, err;
  double cond = std::numeric_limits<double>::infinity();
  bool singular = true;
};

Solve solve(const Mat& a, const Mat& da, const VecX& b, const VecX& db) {
  Solve s;
  Eigen::FullPivLU<Mat> lu(a);
  if (lu.rank() < a.rows()) return s;
  const Mat inv = lu.inverse();
  s.cond = a.cwiseAbs().colwise().sum().maxCoeff() * inv.cwiseAbs().colwise().sum().maxCoeff();
  if (!std::isfinite(s.cond)) return s;
  s.singular = false;
  s.y = lu.solve(b);
  s.err = inv.cwiseAbs() * (db.cwiseAbs() + da.cwiseAbs() * s.y.cwiseAbs());
  return s;
}

/// The integrals a continuous scheme is formed from, at x: for part P (0: S, the evaluation
/// point's side; 1: O, the rest), M_P[t][a] = int psi_t m_a and J_P[t] = int psi_t f in the
/// scaled variable rho = (y - x) / h (psi_t the kernel's derivative table, m_a the Taylor
/// monomials of the basis, t, a < nb), each with its estimated absolute error; part 2 is
/// N = S + O, the two parts added. Values and errors are in rho (the integrals over y times
/// h^-d).
struct PartIntegrals {
  VectorIntegral integral;  ///< per part, nb * nb moments then nb right-hand sides, in y
  std::size_t nb = 0, block = 0;
  double jac = 1;           ///< h^-d: dy = h^d d rho

  double M(int part, std::size_t t, std::size_t a) const { return integral.value[at(part) + t * nb + a] * jac; }
  double dM(int part, std::size_t t, std::size_t a) const { return integral.error[at(part) + t * nb + a] * jac; }
  double J(int part, std::size_t t) const { return integral.value[at(part) + nb * nb + t] * jac; }
  double dJ(int part, std::size_t t) const { return integral.error[at(part) + nb * nb + t] * jac; }
  // part: 0 S, 1 O, 2 N = S + O
  double Mp(int part, std::size_t t, std::size_t a) const { return part == 2 ? M(0, t, a) + M(1, t, a) : M(part, t, a); }
  double dMp(int part, std::size_t t, std::size_t a) const { return part == 2 ? dM(0, t, a) + dM(1, t, a) : dM(part, t, a); }
  double Jp(int part, std::size_t t) const { return part == 2 ? J(0, t) + J(1, t) : J(part, t); }
  double dJp(int part, std::size_t t) const { return part == 2 ? dJ(0, t) + dJ(1, t) : dJ(part, t); }

 private:
  std::size_t at(int part) const { return static_cast<std::size_t>(part) * block; }
};

/// Integrates the moments and right-hand sides of the Taylor basis of `order` over the support
/// ball within the domain (the pair kernel's support), split by side against side_x (PartIntegrals). The absolute tolerance
/// is meant for the dimensionless moments, so it is scaled by h^d (the integrals are in y).
template <int Dim>
PartIntegrals integrate_parts(const PairKernel<Dim>& pair, const Domain<Dim>& domain, const Vec<Dim, double>& x,
                              const Field<Dim>& field, const Tolerance& tol, int order, int side_x) {
  const auto basis = taylor_basis<Dim>(order);
  PartIntegrals parts;
  parts.nb = basis.size();
  parts.block = parts.nb * parts.nb + parts.nb;
  const std::size_t nb = parts.nb, block = parts.block, n = 2 * block;
  const double h = pair.h;
  const Integrand<Dim> integrand = [&](const Vec<Dim, double>& r, int side, std::span<double> out) {
    const Vec<Dim, double> rho = r / h;
    double psi[20], mono[20];  // at most C(3 + 3, 3) = 20 terms
    pair(r, order, std::span<double>(psi, nb));
    for (std::size_t a = 0; a < nb; ++a) mono[a] = taylor_monomial<Dim, double>(basis[a], rho);
    const double f = field.value(Vec<Dim, double>(x + r), side);
    const std::size_t off = side == side_x ? 0 : block;
    for (std::size_t t = 0; t < nb; ++t) {
      if (psi[t] == 0) continue;
      for (std::size_t a = 0; a < nb; ++a) out[off + t * nb + a] += psi[t] * mono[a];
      out[off + nb * nb + t] += psi[t] * f;
    }
  };
  const Tolerance scaled{tol.relative, tol.absolute * std::pow(h, Dim)};
  parts.integral = integrate_ball<Dim>(x, pair.radius, pair.knots, domain, n, integrand, scaled, pair.kinks(domain));
  parts.jac = std::pow(h, -Dim);
  return parts;
}

/// A solved system's condition number and singularity into the result (the largest, and any).
template <int Dim>
void record(const Solve& s, ContinuousResult<Dim>& res) {
  res.cond = std::max(res.cond, s.cond);
  res.singular = res.singular || s.singular;
}

/// Shepard over `part`: value int f W / int W and its error from the integrals' errors;
/// singular unless int W > 0.
template <int Dim>
void shepard_part(const PartIntegrals& m, int part, double& value, double& err, ContinuousResult<Dim>& res) {
  const double m0 = m.Mp(part, 0, 0), j0 = m.Jp(part, 0);
  value = j0 / m0;
  err = (m.dJp(part, 0) + std::fabs(value) * m.dMp(part, 0, 0)) / std::fabs(m0);
  if (!(m0 > 0)) res.singular = true;
}

/// The value output (outputs: the value and the gradient, in canonical order) and its error.
template <int Dim>
void set_value(double v, double dv, ContinuousResult<Dim>& res) {
  res.outputs = derivative_outputs<Dim>(taylor_basis<Dim>(1));
  res.values.push_back(v);
  res.errors.push_back(dv);
}

/// The gradient system B y = rhs, B[b][a] = M[1+b][1+a] over `part`: y / h appended to the
/// values (NaN where singular), its propagated error to the errors.
template <int Dim>
void gradient_system(const PartIntegrals& m, int part, double h, const VecX& rhs, const VecX& drhs, ContinuousResult<Dim>& res) {
  Mat b(Dim, Dim), db(Dim, Dim);
  for (int r = 0; r < Dim; ++r)
    for (int c = 0; c < Dim; ++c) {
      b(r, c) = m.Mp(part, 1 + static_cast<std::size_t>(r), 1 + static_cast<std::size_t>(c));
      db(r, c) = m.dMp(part, 1 + static_cast<std::size_t>(r), 1 + static_cast<std::size_t>(c));
    }
  const Solve s = solve(b, db, rhs, drhs);
  record(s, res);
  for (int a = 0; a < Dim; ++a) {
    res.values.push_back(s.singular ? std::nan("") : s.y[a] / h);
    res.errors.push_back(s.singular ? std::nan("") : s.err[a] / h);
  }
}

/// cspm's right-hand side over `part`: int (f - f(x)) psi_b, and its error.
template <int Dim>
void cspm_rhs(const PartIntegrals& m, int part, double fi, VecX& rhs, VecX& drhs) {
  rhs.resize(Dim);
  drhs.resize(Dim);
  for (int b = 0; b < Dim; ++b) {
    const auto t = 1 + static_cast<std::size_t>(b);
    rhs[b] = m.Jp(part, t) - fi * m.Mp(part, t, 0);
    drhs[b] = m.dJp(part, t) + std::fabs(fi) * m.dMp(part, t, 0);
  }
}

/// sph over N: value norm int f W, gradient -norm / h int (f - f(x)) psi.
template <int Dim>
void sph_form(const PartIntegrals& m, const Kernel& kernel, double h, double fi, ContinuousResult<Dim>& res) {
  const double norm = kernel.normalisation<Dim, double>();
  set_value(norm * m.Jp(2, 0), norm * m.dJp(2, 0), res);
  for (int b = 0; b < Dim; ++b) {
    const auto t = 1 + static_cast<std::size_t>(b);
    res.values.push_back(-norm / h * (m.Jp(2, t) - fi * m.Mp(2, t, 0)));
    res.errors.push_back(norm / h * (m.dJp(2, t) + std::fabs(fi) * m.dMp(2, t, 0)));
  }
}

/// shepard over N: the value only.
template <int Dim>
void shepard_form(const PartIntegrals& m, ContinuousResult<Dim>& res) {
  double v, dv;
  shepard_part(m, 2, v, dv, res);
  res.outputs = {Output<Dim>(MultiIndex<Dim>{})};
  res.values = {v};
  res.errors = {dv};
}

/// cspm over `part` (N for cspm, S for dsph-fixed): shepard's value, then the gradient system.
template <int Dim>
void cspm_form(const PartIntegrals& m, int part, double h, double fi, ContinuousResult<Dim>& res) {
  double v, dv;
  shepard_part(m, part, v, dv, res);
  set_value(v, dv, res);
  VecX rhs, drhs;
  cspm_rhs<Dim>(m, part, fi, rhs, drhs);
  gradient_system(m, part, h, rhs, drhs, res);
}

/// dsph: [int_S f W + f(x) int_O W] / int_N W; B over N, right-hand side int_S (f - f(x)) psi
/// + int_O ((y - x).g) psi with g the prior gradient at x.
template <int Dim>
void dsph_form(const PartIntegrals& m, double h, double fi, const Vec<Dim, double>& gi, ContinuousResult<Dim>& res) {
  const double m0 = m.Mp(2, 0, 0);
  const double v = (m.J(0, 0) + fi * m.M(1, 0, 0)) / m0;
  set_value(v, (m.dJ(0, 0) + std::fabs(fi) * m.dM(1, 0, 0) + std::fabs(v) * m.dMp(2, 0, 0)) / std::fabs(m0), res);
  VecX rhs(Dim), drhs(Dim);
  for (int b = 0; b < Dim; ++b) {
    const auto t = 1 + static_cast<std::size_t>(b);
    rhs[b] = m.J(0, t) - fi * m.M(0, t, 0);
    drhs[b] = m.dJ(0, t) + std::fabs(fi) * m.dM(0, t, 0);
    for (int a = 0; a < Dim; ++a) {
      rhs[b] += h * gi[a] * m.M(1, t, 1 + static_cast<std::size_t>(a));
      drhs[b] += h * std::fabs(gi[a]) * m.dM(1, t, 1 + static_cast<std::size_t>(a));
    }
  }
  gradient_system(m, 2, h, rhs, drhs, res);
}

/// rsphK (part N) and rdsphK (part S): the full moment system of order K, its solution
/// unscaled by h^-|a| for each output a (NaN where singular).
template <int Dim>
void moment_form(const PartIntegrals& m, int part, int order, double h, ContinuousResult<Dim>& res) {
  const auto nk = static_cast<std::size_t>(n_taylor_terms(Dim, order));
  Mat a(nk, nk), da(nk, nk);
  VecX b(nk), db(nk);
  for (std::size_t t = 0; t < nk; ++t) {
    for (std::size_t c = 0; c < nk; ++c) {
      a(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(c)) = m.Mp(part, t, c);
      da(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(c)) = m.dMp(part, t, c);
    }
    b[static_cast<Eigen::Index>(t)] = m.Jp(part, t);
    db[static_cast<Eigen::Index>(t)] = m.dJp(part, t);
  }
  const Solve s = solve(a, da, b, db);
  record(s, res);
  res.outputs = derivative_outputs<Dim>(taylor_basis<Dim>(order));
  for (std::size_t c = 0; c < nk; ++c) {
    const double unscale = std::pow(h, res.outputs[c].order());
    res.values.push_back(s.singular ? std::nan("") : s.y[static_cast<Eigen::Index>(c)] / unscale);
    res.errors.push_back(s.singular ? std::nan("") : s.err[static_cast<Eigen::Index>(c)] / unscale);
  }
}

/// sph-sym over N: G = int (f(x) + f(y)) grad_x W dy = -norm / h int (f + f(x)) psi_grad drho.
template <int Dim>
void sph_sym_form(const PartIntegrals& m, const Kernel& kernel, double h, double fi, ContinuousResult<Dim>& res) {
  const double norm = kernel.normalisation<Dim, double>();
  for (int b = 0; b < Dim; ++b) {
    const auto t = 1 + static_cast<std::size_t>(b);
    res.outputs.emplace_back(axis_index<Dim>(b, 1));
    res.values.push_back(-norm / h * (m.Jp(2, t) + fi * m.Mp(2, t, 0)));
    res.errors.push_back(norm / h * (m.dJp(2, t) + std::fabs(fi) * m.dMp(2, t, 0)));
  }
}

/// sph's Laplacian over N: int (f(y) - f(x)) lap W dy = norm / h^2 sum_c int (f - f(x)) psi_{2 e_c} drho.
template <int Dim>
void sph_laplacian_form(const PartIntegrals& m, const Kernel& kernel, double h, double fi, ContinuousResult<Dim>& res) {
  const double norm = kernel.normalisation<Dim, double>();
  double v = 0, dv = 0;
  for (int c = 0; c < Dim; ++c) {
    const auto t = static_cast<std::size_t>(canonical_position<Dim>(axis_index<Dim>(c, 2)));
    v += m.Jp(2, t) - fi * m.Mp(2, t, 0);
    dv += m.dJp(2, t) + std::fabs(fi) * m.dMp(2, t, 0);
  }
  res.outputs = {laplacian_output<Dim>()};
  res.values = {norm / (h * h) * v};
  res.errors = {norm / (h * h) * dv};
}

/// Brookshaw's (eta2 = 0) and Morris's (eta2 = 0.01) Laplacian over N:
///   2 int (f(x) - f(y)) (x - y) . grad_x W / (|x - y|^2 + eta^2 h^2) dy
///   = -2 norm / h^2 int (f - f(x)) (rho . psi_grad) / (|rho|^2 + eta2) drho.
/// The integrand is bounded at rho = 0 (psi_grad ~ rho there) and taken as 0 at that one point.
template <int Dim>
void brookshaw_form(const Kernel& kernel, const PairKernel<Dim>& pair, double eta2, const Domain<Dim>& domain, const Vec<Dim, double>& x,
                    const Field<Dim>& field, double fi, const Tolerance& tol, ContinuousResult<Dim>& res) {
  const double h = pair.h;
  const Integrand<Dim> integrand = [&](const Vec<Dim, double>& r, int side, std::span<double> out) {
    const Vec<Dim, double> rho = r / h;
    const double rr = rho.squaredNorm() + eta2;
    if (rr == 0) return;
    double psi[1 + Dim];
    pair(r, 1, std::span<double>(psi, 1 + Dim));
    double dot = 0;
    for (int a = 0; a < Dim; ++a) dot += rho[a] * psi[1 + a];
    const double q = dot / rr;
    out[0] += q * field.value(Vec<Dim, double>(x + r), side);
    out[1] += q;
  };
  const Tolerance scaled{tol.relative, tol.absolute * std::pow(h, Dim)};
  const VectorIntegral in = integrate_ball<Dim>(x, pair.radius, pair.knots, domain, 2, integrand, scaled, pair.kinks(domain));
  res.report = in.report;
  const double c = 2 * kernel.normalisation<Dim, double>() / (h * h) * std::pow(h, -Dim);  // the integrals are in y
  res.outputs = {laplacian_output<Dim>()};
  res.values = {-c * (in.value[0] - fi * in.value[1])};
  res.errors = {c * (in.error[0] + std::fabs(fi) * in.error[1])};
}

/// Fatehi & Manzari's corrected Laplacian over N, the discrete scheme's construction with the
/// sums replaced by integrals in rho (mfv/schemes pair_schemes.cpp): e = -rho / |rho|,
/// gamma = -psi_grad, g(f) the continuous CSPM gradient B^-1 int (f - f(x)) psi_grad (B = int
/// psi_grad rho^T), T(f) = int 2 e gamma^T [(f(x) - f) / |rho| - e . g(f)], Bhat the symmetric
/// tensor with Bhat : T(m_b) = lap m_b for the quadratic Taylor monomials, L = Bhat : T(f) / h^2.
/// The kernel's normalisation cancels. The error is propagated to first order from the
/// integrals' errors through the solves (solve()) and the contractions.
template <int Dim>
void fatehi_manzari_form(const PairKernel<Dim>& pair, const Domain<Dim>& domain, const Vec<Dim, double>& x,
                         const Field<Dim>& field, double fi, const Tolerance& tol, ContinuousResult<Dim>& res) {
  const double h = pair.h;
  constexpr int n_sym = Dim * (Dim + 1) / 2;
  constexpr std::size_t D = Dim, D2 = D * D;
  const auto quadratics = homogeneous_basis<Dim>(2);
  // Fields u = 0: f, 1: the constant 1, 2 + q: quadratic q. Layout: P[u][p][c] = int rho_p psi_c u / |rho|^2
  // (= int e_p gamma_c u / |rho|), then Q[p][c][s] = int rho_p psi_c rho_s / |rho|^2 (= -int e_p gamma_c e_s),
  // then the CSPM integrals R[u][c] = int psi_c u and B[c][a] = int psi_c rho_a.
  const std::size_t n_fields = 2 + quadratics.size();
  const std::size_t at_q = n_fields * D2, at_r = at_q + D2 * D, at_b = at_r + n_fields * D, n = at_b + D2;
  const Integrand<Dim> integrand = [&](const Vec<Dim, double>& r, int side, std::span<double> out) {
    const Vec<Dim, double> rho = r / h;
    const double rr = rho.squaredNorm();
    if (rr == 0) return;
    double psi[1 + Dim], u[2 + Dim * (Dim + 1) / 2];
    pair(r, 1, std::span<double>(psi, 1 + Dim));
    u[0] = field.value(Vec<Dim, double>(x + r), side);
    u[1] = 1;
    for (std::size_t q = 0; q < quadratics.size(); ++q) u[2 + q] = taylor_monomial<Dim, double>(quadratics[q], rho);
    for (std::size_t p = 0; p < D; ++p)
      for (std::size_t c = 0; c < D; ++c) {
        const double k = rho[static_cast<int>(p)] * psi[1 + c] / rr;
        for (std::size_t f = 0; f < n_fields; ++f) out[f * D2 + p * D + c] += k * u[f];
        for (std::size_t a = 0; a < D; ++a) out[at_q + (p * D + c) * D + a] += k * rho[static_cast<int>(a)];
      }
    for (std::size_t c = 0; c < D; ++c) {
      for (std::size_t f = 0; f < n_fields; ++f) out[at_r + f * D + c] += psi[1 + c] * u[f];
      for (std::size_t a = 0; a < D; ++a) out[at_b + c * D + a] += psi[1 + c] * rho[static_cast<int>(a)];
    }
  };
  const Tolerance scaled{tol.relative, tol.absolute * std::pow(h, Dim)};
  const VectorIntegral in = integrate_ball<Dim>(x, pair.radius, pair.knots, domain, n, integrand, scaled, pair.kinks(domain));
  res.report = in.report;
  res.outputs = {laplacian_output<Dim>()};
  const double jac = std::pow(h, -Dim);  // the integrals are in y; the construction is in rho
  const auto v = [&](std::size_t k) { return in.value[k] * jac; };
  const auto dv = [&](std::size_t k) { return in.error[k] * jac; };
  Mat b(Dim, Dim), db(Dim, Dim);
  for (std::size_t c = 0; c < D; ++c)
    for (std::size_t a = 0; a < D; ++a) {
      b(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(a)) = v(at_b + c * D + a);
      db(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(a)) = dv(at_b + c * D + a);
    }
  // T(u) and its error for field u with value u0 at x (f(x) for the field, 0 for the quadratics).
  const auto bracket = [&](std::size_t f, double u0, Mat& t, Mat& dt) {
    VecX rhs(Dim), drhs(Dim);
    for (std::size_t c = 0; c < D; ++c) {
      rhs[static_cast<Eigen::Index>(c)] = v(at_r + f * D + c) - u0 * v(at_r + D + c);
      drhs[static_cast<Eigen::Index>(c)] = dv(at_r + f * D + c) + std::fabs(u0) * dv(at_r + D + c);
    }
    const Solve g = solve(b, db, rhs, drhs);
    record(g, res);
    t = Mat::Zero(Dim, Dim);
    dt = Mat::Zero(Dim, Dim);
    if (g.singular) return;
    for (std::size_t p = 0; p < D; ++p)
      for (std::size_t c = 0; c < D; ++c) {
        const std::size_t pc = p * D + c;
        double val = u0 * v(D2 + pc) - v(f * D2 + pc), err = std::fabs(u0) * dv(D2 + pc) + dv(f * D2 + pc);
        for (std::size_t a = 0; a < D; ++a) {
          const auto ga = static_cast<Eigen::Index>(a);
          val += g.y[ga] * v(at_q + pc * D + a);  // - e . g with e_p gamma_c e_a = -Q
          err += std::fabs(g.y[ga]) * dv(at_q + pc * D + a) + g.err[ga] * std::fabs(v(at_q + pc * D + a));
        }
        t(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(c)) = 2 * val;
        dt(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(c)) = 2 * err;
      }
  };
  const auto pairs = symmetric_pairs<Dim>();
  const auto contract = [&](const Mat& t, int w) { return symmetric_contraction(t, pairs[static_cast<std::size_t>(w)]); };
  Mat g(n_sym, n_sym), dg(n_sym, n_sym), t, dt;
  VecX rhs = VecX::Zero(n_sym);
  for (int q = 0; q < n_sym; ++q) {
    bracket(2 + static_cast<std::size_t>(q), 0, t, dt);
    for (int w = 0; w < n_sym; ++w) {
      g(q, w) = contract(t, w);
      dg(q, w) = contract(dt, w);
    }
    rhs[q] = laplacian_at_origin<Dim, double>(quadratics[static_cast<std::size_t>(q)]);
  }
  const Solve bhat = solve(g, dg, rhs, VecX::Zero(n_sym));
  record(bhat, res);
  bracket(0, fi, t, dt);
  if (bhat.singular || res.singular) {
    res.values = {std::nan("")};
    res.errors = {std::nan("")};
    return;
  }
  double l = 0, dl = 0;
  for (int w = 0; w < n_sym; ++w) {
    l += bhat.y[w] * contract(t, w);
    dl += std::fabs(bhat.y[w]) * contract(dt, w) + bhat.err[w] * std::fabs(contract(t, w));
  }
  res.values = {l / (h * h)};
  res.errors = {dl / (h * h)};
}

}  // namespace

template <int Dim>
ContinuousResult<Dim> continuous_evaluate(const std::string& scheme, const Kernel& kernel, double h, const Domain<Dim>& domain,
                                          const Vec<Dim, double>& x, const Field<Dim>& field, const Tolerance& tol,
                                          std::optional<int> side_of_x) {
  return continuous_evaluate<Dim>(scheme, kernel, SmoothingField<Dim>::uniform(h), domain, x, field, tol, side_of_x);
}

template <int Dim>
ContinuousResult<Dim> continuous_evaluate(const std::string& scheme, const Kernel& kernel, const SmoothingField<Dim>& smoothing,
                                          const Domain<Dim>& domain, const Vec<Dim, double>& x, const Field<Dim>& field,
                                          const Tolerance& tol, std::optional<int> side_of_x, std::optional<double> h_of_x) {
  const SchemeName name = parse(scheme);
  const bool moment_family = name.family == "rsph" || name.family == "rdsph";
  const int kernel_order = moment_family || name.family == "sph-laplacian" ? name.order : (name.family == "shepard" ? 0 : 1);
  if (kernel.smoothness() < kernel_order)
    throw UnsupportedError("scheme " + scheme + " needs kernel derivatives of order " + std::to_string(kernel_order) +
                           "; kernel " + kernel.name() + " is only C" + std::to_string(kernel.smoothness()));
  const PairKernel<Dim> pair = pair_kernel<Dim>(kernel, smoothing, x, h_of_x);
  const double h = pair.h;
  const int order = std::max(1, name.order);
  const int side_x = side_of_x ? *side_of_x : domain.side(x);
  ContinuousResult<Dim> res;
  const double fi = field.value(x, side_x);
  const auto refuse_bad_h = [&] {
    if (pair.non_positive_h) throw InputError("continuous form: the smoothing length is not positive somewhere in the support");
  };
  if (name.family == "brookshaw" || name.family == "morris") {
    brookshaw_form<Dim>(kernel, pair, name.family == "morris" ? 0.01 : 0.0, domain, x, field, fi, tol, res);
    refuse_bad_h();
    return res;
  }
  if (name.family == "fatehi-manzari") {
    fatehi_manzari_form<Dim>(pair, domain, x, field, fi, tol, res);
    refuse_bad_h();
    return res;
  }
  const PartIntegrals parts = integrate_parts<Dim>(pair, domain, x, field, tol, order, side_x);
  refuse_bad_h();
  res.report = parts.integral.report;
  const Vec<Dim, double> gi = field.gradient(x, side_x);
  if (name.family == "sph-sym") {
    sph_sym_form(parts, kernel, h, fi, res);
  } else if (name.family == "sph-laplacian") {
    sph_laplacian_form(parts, kernel, h, fi, res);
  } else if (name.family == "sph") {
    sph_form(parts, kernel, h, fi, res);
  } else if (name.family == "shepard") {
    shepard_form(parts, res);
  } else if (name.family == "cspm" || name.family == "dsph-fixed") {
    cspm_form(parts, name.family == "cspm" ? 2 : 0, h, fi, res);
  } else if (name.family == "dsph") {
    dsph_form(parts, h, fi, gi, res);
  } else {
    moment_form(parts, name.family == "rsph" ? 2 : 0, name.order, h, res);
  }
  return res;
}

template <int Dim>
VectorIntegral kernel_moments(const Kernel& kernel, double h, const Domain<Dim>& domain, const Vec<Dim, double>& x, int order,
                              const Tolerance& tol) {
  const auto basis = taylor_basis<Dim>(order);
  const TableFn<Dim> table = table_of<Dim>(kernel);
  const double norm = kernel.normalisation<Dim, double>() * std::pow(h, -Dim);
  std::vector<double> knots;
  for (const int q : kernel.knots()) knots.push_back(q * h);
  const Integrand<Dim> integrand = [&](const Vec<Dim, double>& r, int, std::span<double> out) {
    double w[1];
    table(Vec<Dim, double>(r / h), 0, std::span<double>(w, 1));
    for (std::size_t a = 0; a < basis.size(); ++a) {
      double m = norm * w[0];
      for (int c = 0; c < Dim; ++c)
        for (int e = 0; e < basis[a][static_cast<std::size_t>(c)]; ++e) m *= r[c];
      out[a] += m;
    }
  };
  const Tolerance scaled{tol.relative, tol.absolute * std::pow(h, Dim)};
  return integrate_ball<Dim>(x, kernel.support() * h, knots, domain, basis.size(), integrand, scaled);
}

template ContinuousResult<1> continuous_evaluate<1>(const std::string&, const Kernel&, double, const Domain<1>&, const Vec<1, double>&, const Field<1>&, const Tolerance&, std::optional<int>);
template ContinuousResult<2> continuous_evaluate<2>(const std::string&, const Kernel&, double, const Domain<2>&, const Vec<2, double>&, const Field<2>&, const Tolerance&, std::optional<int>);
template ContinuousResult<3> continuous_evaluate<3>(const std::string&, const Kernel&, double, const Domain<3>&, const Vec<3, double>&, const Field<3>&, const Tolerance&, std::optional<int>);
template ContinuousResult<1> continuous_evaluate<1>(const std::string&, const Kernel&, const SmoothingField<1>&, const Domain<1>&, const Vec<1, double>&, const Field<1>&, const Tolerance&, std::optional<int>, std::optional<double>);
template VectorIntegral kernel_moments<1>(const Kernel&, double, const Domain<1>&, const Vec<1, double>&, int, const Tolerance&);
template ContinuousResult<2> continuous_evaluate<2>(const std::string&, const Kernel&, const SmoothingField<2>&, const Domain<2>&, const Vec<2, double>&, const Field<2>&, const Tolerance&, std::optional<int>, std::optional<double>);
template VectorIntegral kernel_moments<2>(const Kernel&, double, const Domain<2>&, const Vec<2, double>&, int, const Tolerance&);
template ContinuousResult<3> continuous_evaluate<3>(const std::string&, const Kernel&, const SmoothingField<3>&, const Domain<3>&, const Vec<3, double>&, const Field<3>&, const Tolerance&, std::optional<int>, std::optional<double>);
template VectorIntegral kernel_moments<3>(const Kernel&, double, const Domain<3>&, const Vec<3, double>&, int, const Tolerance&);

}  // namespace mfv::quadrature
