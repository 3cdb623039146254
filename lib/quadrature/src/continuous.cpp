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

struct SchemeName {
  std::string family;  // sph, shepard, cspm, dsph, dsph-fixed, rsph, rdsph
  int order = 1;
};

SchemeName parse(const std::string& s) {
  for (const char* f : {"sph", "shepard", "cspm", "dsph", "dsph-fixed"})
    if (s == f) return {s, 1};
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

}  // namespace

template <int Dim>
ContinuousResult<Dim> continuous_evaluate(const std::string& scheme, const Kernel& kernel, double h, const Domain<Dim>& domain,
                                          const Vec<Dim, double>& x, const Field<Dim>& field, const Tolerance& tol,
                                          std::optional<int> side_of_x) {
  const SchemeName name = parse(scheme);
  const bool moment_family = name.family == "rsph" || name.family == "rdsph";
  const int kernel_order = moment_family ? name.order : (name.family == "shepard" ? 0 : 1);
  if (kernel.smoothness() < kernel_order)
    throw UnsupportedError("scheme " + scheme + " needs kernel derivatives of order " + std::to_string(kernel_order) +
                           "; kernel " + kernel.name() + " is only C" + std::to_string(kernel.smoothness()));
  if (!(h > 0)) throw InputError("continuous form: h must be positive");
  const int order = std::max(1, moment_family ? name.order : 1);
  const auto basis = taylor_basis<Dim>(order);
  const std::size_t nb = basis.size(), block = nb * nb + nb, n = 2 * block;
  const int side_x = side_of_x ? *side_of_x : domain.side(x);
  const TableFn<Dim> table = table_of<Dim>(kernel);
  std::vector<double> knots;
  for (const int q : kernel.knots()) knots.push_back(q * h);
  // Components: for part P (0: S, the evaluation point's side; 1: O), M_P[t][a] = int psi_t m_a
  // and J_P[t] = int psi_t f, in the scaled variable rho = (y - x) / h.
  const Integrand<Dim> integrand = [&](const Vec<Dim, double>& r, int side, std::span<double> out) {
    const Vec<Dim, double> rho = r / h;
    double psi[20], mono[20];  // at most C(3 + 3, 3) = 20 terms
    table(rho, order, std::span<double>(psi, nb));
    for (std::size_t a = 0; a < nb; ++a) mono[a] = taylor_monomial<Dim, double>(basis[a], rho);
    const double f = field.value(Vec<Dim, double>(x + r), side);
    const std::size_t off = side == side_x ? 0 : block;
    for (std::size_t t = 0; t < nb; ++t) {
      if (psi[t] == 0) continue;
      for (std::size_t a = 0; a < nb; ++a) out[off + t * nb + a] += psi[t] * mono[a];
      out[off + nb * nb + t] += psi[t] * f;
    }
  };
  // The integrals are formed in y (dy = h^d d rho); the absolute tolerance is meant for the
  // dimensionless moments, so it is scaled by h^d.
  const Tolerance scaled{tol.relative, tol.absolute * std::pow(h, Dim)};
  const auto integral = integrate_ball<Dim>(x, kernel.support() * h, knots, domain, n, integrand, scaled);
  const double jac = std::pow(h, -Dim);  // dy = h^d d rho
  const auto M = [&](int part, std::size_t t, std::size_t a) { return integral.value[static_cast<std::size_t>(part) * block + t * nb + a] * jac; };
  const auto dM = [&](int part, std::size_t t, std::size_t a) { return integral.error[static_cast<std::size_t>(part) * block + t * nb + a] * jac; };
  const auto J = [&](int part, std::size_t t) { return integral.value[static_cast<std::size_t>(part) * block + nb * nb + t] * jac; };
  const auto dJ = [&](int part, std::size_t t) { return integral.error[static_cast<std::size_t>(part) * block + nb * nb + t] * jac; };
  // part: 0 S, 1 O, 2 N = S + O
  const auto Mp = [&](int part, std::size_t t, std::size_t a) { return part == 2 ? M(0, t, a) + M(1, t, a) : M(part, t, a); };
  const auto dMp = [&](int part, std::size_t t, std::size_t a) { return part == 2 ? dM(0, t, a) + dM(1, t, a) : dM(part, t, a); };
  const auto Jp = [&](int part, std::size_t t) { return part == 2 ? J(0, t) + J(1, t) : J(part, t); };
  const auto dJp = [&](int part, std::size_t t) { return part == 2 ? dJ(0, t) + dJ(1, t) : dJ(part, t); };

  ContinuousResult<Dim> res;
  res.report = integral.report;
  const double fi = field.value(x, side_x);
  const Vec<Dim, double> gi = field.gradient(x, side_x);
  const auto record = [&](const Solve& s) {
    res.cond = std::max(res.cond, s.cond);
    res.singular = res.singular || s.singular;
  };
  const auto shepard = [&](int part, double& value, double& err) {
    const double m0 = Mp(part, 0, 0), j0 = Jp(part, 0);
    value = j0 / m0;
    err = (dJp(part, 0) + std::fabs(value) * dMp(part, 0, 0)) / std::fabs(m0);
    if (!(m0 > 0)) res.singular = true;
  };
  // The gradient system: B[b][a] = M[1+b][1+a] over `part`, rhs given.
  const auto gradient = [&](int part, const VecX& rhs, const VecX& drhs, std::vector<double>& out, std::vector<double>& err) {
    Mat b(Dim, Dim), db(Dim, Dim);
    for (int r = 0; r < Dim; ++r)
      for (int c = 0; c < Dim; ++c) {
        b(r, c) = Mp(part, 1 + static_cast<std::size_t>(r), 1 + static_cast<std::size_t>(c));
        db(r, c) = dMp(part, 1 + static_cast<std::size_t>(r), 1 + static_cast<std::size_t>(c));
      }
    const Solve s = solve(b, db, rhs, drhs);
    record(s);
    for (int a = 0; a < Dim; ++a) {
      out.push_back(s.singular ? std::nan("") : s.y[a] / h);
      err.push_back(s.singular ? std::nan("") : s.err[a] / h);
    }
  };
  const auto cspm_rhs = [&](int part, VecX& rhs, VecX& drhs) {
    rhs.resize(Dim);
    drhs.resize(Dim);
    for (int b = 0; b < Dim; ++b) {
      const auto t = 1 + static_cast<std::size_t>(b);
      rhs[b] = Jp(part, t) - fi * Mp(part, t, 0);
      drhs[b] = dJp(part, t) + std::fabs(fi) * dMp(part, t, 0);
    }
  };
  const auto value_and_gradient = [&](double v, double dv) {
    res.outputs = taylor_basis<Dim>(1);
    res.values.push_back(v);
    res.errors.push_back(dv);
  };
  if (name.family == "sph") {
    const double norm = kernel.normalisation<Dim, double>();
    value_and_gradient(norm * Jp(2, 0), norm * dJp(2, 0));
    for (int b = 0; b < Dim; ++b) {
      const auto t = 1 + static_cast<std::size_t>(b);
      res.values.push_back(-norm / h * (Jp(2, t) - fi * Mp(2, t, 0)));
      res.errors.push_back(norm / h * (dJp(2, t) + std::fabs(fi) * dMp(2, t, 0)));
    }
  } else if (name.family == "shepard") {
    double v, dv;
    shepard(2, v, dv);
    res.outputs = {MultiIndex<Dim>{}};
    res.values = {v};
    res.errors = {dv};
  } else if (name.family == "cspm" || name.family == "dsph-fixed") {
    const int part = name.family == "cspm" ? 2 : 0;
    double v, dv;
    shepard(part, v, dv);
    value_and_gradient(v, dv);
    VecX rhs, drhs;
    cspm_rhs(part, rhs, drhs);
    gradient(part, rhs, drhs, res.values, res.errors);
  } else if (name.family == "dsph") {
    const double m0 = Mp(2, 0, 0);
    const double v = (J(0, 0) + fi * M(1, 0, 0)) / m0;
    value_and_gradient(v, (dJ(0, 0) + std::fabs(fi) * dM(1, 0, 0) + std::fabs(v) * dMp(2, 0, 0)) / std::fabs(m0));
    VecX rhs(Dim), drhs(Dim);
    for (int b = 0; b < Dim; ++b) {
      const auto t = 1 + static_cast<std::size_t>(b);
      rhs[b] = J(0, t) - fi * M(0, t, 0);
      drhs[b] = dJ(0, t) + std::fabs(fi) * dM(0, t, 0);
      for (int a = 0; a < Dim; ++a) {
        rhs[b] += h * gi[a] * M(1, t, 1 + static_cast<std::size_t>(a));
        drhs[b] += h * std::fabs(gi[a]) * dM(1, t, 1 + static_cast<std::size_t>(a));
      }
    }
    gradient(2, rhs, drhs, res.values, res.errors);
  } else {
    const int part = name.family == "rsph" ? 2 : 0;
    const auto nk = static_cast<std::size_t>(n_taylor_terms(Dim, name.order));
    Mat a(nk, nk), da(nk, nk);
    VecX b(nk), db(nk);
    for (std::size_t t = 0; t < nk; ++t) {
      for (std::size_t c = 0; c < nk; ++c) {
        a(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(c)) = Mp(part, t, c);
        da(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(c)) = dMp(part, t, c);
      }
      b[static_cast<Eigen::Index>(t)] = Jp(part, t);
      db[static_cast<Eigen::Index>(t)] = dJp(part, t);
    }
    const Solve s = solve(a, da, b, db);
    record(s);
    res.outputs = taylor_basis<Dim>(name.order);
    for (std::size_t c = 0; c < nk; ++c) {
      const double unscale = std::pow(h, degree<Dim>(res.outputs[c]));
      res.values.push_back(s.singular ? std::nan("") : s.y[static_cast<Eigen::Index>(c)] / unscale);
      res.errors.push_back(s.singular ? std::nan("") : s.err[static_cast<Eigen::Index>(c)] / unscale);
    }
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
template VectorIntegral kernel_moments<1>(const Kernel&, double, const Domain<1>&, const Vec<1, double>&, int, const Tolerance&);
template VectorIntegral kernel_moments<2>(const Kernel&, double, const Domain<2>&, const Vec<2, double>&, int, const Tolerance&);
template VectorIntegral kernel_moments<3>(const Kernel&, double, const Domain<3>&, const Vec<3, double>&, int, const Tolerance&);

}  // namespace mfv::quadrature
