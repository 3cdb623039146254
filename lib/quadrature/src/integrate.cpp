#include "mfv/quadrature/integrate.hpp"

#include "mfv/core/error.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <unordered_map>

namespace mfv::quadrature {

namespace {

/// GSL's default handler aborts the process; MFVerify reports statuses instead.
const bool kHandlerOff = [] {
  gsl_set_error_handler_off();
  return true;
}();

constexpr std::size_t kLimit = 2000;  // subintervals per adaptive integral

struct Workspace {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(kLimit);
  ~Workspace() { gsl_integration_workspace_free(w); }
};

struct GaussLegendre {
  gsl_integration_glfixed_table* coarse = gsl_integration_glfixed_table_alloc(10);
  gsl_integration_glfixed_table* fine = gsl_integration_glfixed_table_alloc(20);
  ~GaussLegendre() {
    gsl_integration_glfixed_table_free(coarse);
    gsl_integration_glfixed_table_free(fine);
  }
};

const GaussLegendre& gauss_legendre() {
  static const GaussLegendre gl;
  return gl;
}

void worse(Report& r, int status, const std::string& where) {
  if (status == GSL_SUCCESS || r.status != GSL_SUCCESS) return;
  r.status = status;
  r.message = where + ": " + gsl_strerror(status);
}

/// A scalar view of one component of a memoised vector function of one variable.
struct Component {
  const std::function<const std::vector<double>&(double)>* vector;
  std::size_t index;
  static double call(double t, void* self) {
    auto* c = static_cast<Component*>(self);
    return (*c->vector)(t)[c->index];
  }
};

/// Integrates every component of a vector function over [a, b] with qagp (breakpoints inside),
/// each to the tolerance; the function is memoised so that components share evaluations.
void integrate_components(const std::function<std::vector<double>(double)>& g, std::size_t n, std::vector<double> points,
                          const Tolerance& tol, const std::string& where, std::vector<double>& value,
                          std::vector<double>& error, Report& report) {
  std::unordered_map<std::uint64_t, std::vector<double>> memo;
  const std::function<const std::vector<double>&(double)> cached = [&](double t) -> const std::vector<double>& {
    std::uint64_t key;
    std::memcpy(&key, &t, sizeof key);
    auto it = memo.find(key);
    if (it == memo.end()) it = memo.emplace(key, g(t)).first;
    return it->second;
  };
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  Workspace ws;
  value.assign(n, 0);
  error.assign(n, 0);
  for (std::size_t c = 0; c < n; ++c) {
    Component comp{&cached, c};
    gsl_function fn{&Component::call, &comp};
    double result = 0, abserr = 0;
    const int status = gsl_integration_qagp(&fn, points.data(), points.size(), tol.absolute, tol.relative, kLimit, ws.w,
                                            &result, &abserr);
    // GSL_EROUND with an error estimate within ten times the request means the integral is at
    // the rounding floor (typically a moment that vanishes by symmetry): counted, not a failure.
    if (status == GSL_EROUND && abserr <= 10 * std::max(tol.absolute, tol.relative * std::fabs(result))) {
      ++report.rounding_limited;
    } else if (status != GSL_SUCCESS) {
      // Second opinion: GSL's doubly adaptive CQUAD, piece by piece between the breakpoints (it
      // copes with kinks and jumps the Gauss-Kronrod bisection stalls on). Counted when used.
      double sum = 0, sum_err = 0;
      int cq = GSL_SUCCESS;
      gsl_integration_cquad_workspace* cw = gsl_integration_cquad_workspace_alloc(200);
      for (std::size_t k = 0; k + 1 < points.size() && cq == GSL_SUCCESS; ++k) {
        double r = 0, e = 0;
        std::size_t nevals = 0;
        cq = gsl_integration_cquad(&fn, points[k], points[k + 1], tol.absolute / static_cast<double>(points.size()), tol.relative,
                                   cw, &r, &e, &nevals);
        sum += r;
        sum_err += e;
      }
      gsl_integration_cquad_workspace_free(cw);
      if (cq == GSL_SUCCESS) {
        ++report.fallbacks;
        result = sum;
        abserr = sum_err;
      } else {
        worse(report, status, where + " (component " + std::to_string(c) + ")");
      }
    }
    value[c] = result;
    error[c] = abserr;
  }
}

/// 2D: directions (angles in [0, 2 pi]) of the box corners within the ball and of the crossings
/// of the circles of radius rho (the support and the knots) with the box edges; the angular
/// integrand has kinks there.
std::vector<double> angular_breaks(const Vec<2, double>& x, double radius, std::span<const double> knots,
                                   const Domain<2>& d) {
  const double two_pi = 2 * std::numbers::pi;
  std::vector<double> out{0, two_pi};
  const auto add = [&](double dx, double dy) {
    double a = std::atan2(dy, dx);
    if (a < 0) a += two_pi;
    out.push_back(a);
  };
  for (const double cx : {d.lo[0], d.hi[0]})
    for (const double cy : {d.lo[1], d.hi[1]})
      if (std::hypot(cx - x[0], cy - x[1]) < radius) add(cx - x[0], cy - x[1]);
  std::vector<double> radii(knots.begin(), knots.end());
  radii.push_back(radius);
  for (const double rho : radii)
    for (int axis = 0; axis < 2; ++axis)
      for (const double edge : {d.lo[axis], d.hi[axis]}) {
        const double off = edge - x[axis];
        if (std::fabs(off) >= rho) continue;
        const double along = std::sqrt(rho * rho - off * off);
        for (const double s : {along, -along}) axis == 0 ? add(off, s) : add(s, off);
      }
  if (d.interface) {
    // Where the interface crosses the box edges (corners of the integration region).
    const double cx[4] = {d.lo[0], d.hi[0], d.hi[0], d.lo[0]}, cy[4] = {d.lo[1], d.lo[1], d.hi[1], d.hi[1]};
    for (int e = 0; e < 4; ++e) {
      const Vec<2, Real> a(cx[e], cy[e]), b(cx[(e + 1) % 4], cy[(e + 1) % 4]);
      for (const auto& [t0, t1] : d.interface->inside_intervals(a, b))
        for (const Real t : {t0, t1}) {
          const Vec<2, Real> p = a + t * (b - a);
          const double vx = static_cast<double>(p[0]) - x[0], vy = static_cast<double>(p[1]) - x[1];
          if (std::hypot(vx, vy) < radius && (vx != 0 || vy != 0)) add(vx, vy);
        }
    }
  }
  if (d.interface)
    for (const double rho : radii)
      for (const auto& v : d.interface->circle_crossings(x.cast<Real>(), rho)) {
        const double vx = static_cast<double>(v[0]) - x[0], vy = static_cast<double>(v[1]) - x[1];
        if (std::hypot(vx, vy) <= radius * (1 + 1e-12) && (vx != 0 || vy != 0)) add(vx, vy);
      }
  for (auto& a : out) a = std::clamp(a, 0.0, two_pi);
  return out;
}

/// 3D: the box faces within reach of x, as (axis, signed distance face - x), nonzero and below
/// the radius, in axis order, lower face first.
std::vector<std::pair<int, double>> faces_within(const Vec<3, double>& x, double radius, const Domain<3>& domain) {
  std::vector<std::pair<int, double>> faces;
  for (int a = 0; a < 3; ++a)
    for (const double face : {domain.lo[a], domain.hi[a]})
      if (const double dist = face - x[a]; dist != 0 && std::fabs(dist) < radius) faces.emplace_back(a, dist);
  return faces;
}

/// 3D: the breakpoints in u = cos(polar angle) of the outer integral, where the box faces make
/// kinks: the face z = c (distance dz from x) is reached by rays with |u| > dz / rho, for rho
/// the support radius or a knot; the faces x = c, y = c (distances dx, dy) at azimuths with
/// sqrt(1 - u^2) |cos| or |sin| = d / rho, which exist for |u| < sqrt(1 - (d / rho)^2). At box
/// edges a ray switches from hitting face a (signed distance D_a) to face b where
/// e_a D_b = e_b D_a; in u, the x-z and y-z switches exist for |u| < |D_z| / hypot(D_a, D_z).
std::vector<double> polar_breaks(const Vec<3, double>& x, const std::vector<double>& radii,
                                 const std::vector<std::pair<int, double>>& faces, const Domain<3>& domain) {
  std::vector<double> polar{-1, 0, 1};
  for (const double rho : radii)
    for (int a = 0; a < 3; ++a)
      for (const double face : {domain.lo[a], domain.hi[a]}) {
        const double dist = std::fabs(face - x[a]);
        if (dist >= rho) continue;
        if (a == 2) {
          polar.push_back(dist / rho);
          polar.push_back(-dist / rho);
        } else {
          const double u = std::sqrt(1 - (dist / rho) * (dist / rho));
          polar.push_back(u);
          polar.push_back(-u);
        }
      }
  for (const auto& [a, da] : faces)
    for (const auto& [b, db] : faces)
      if (a < 2 && b == 2) {
        const double u = std::fabs(db) / std::hypot(da, db);
        polar.push_back(u);
        polar.push_back(-u);
      }
  return polar;
}

/// 3D: the breakpoints in the azimuth phi in [0, 2 pi] of the inner integral at u (s =
/// sqrt(1 - u^2)): the quadrants, the x-y box edges, the switches between the side faces and
/// the z faces, and the circles of the radii on the side faces.
std::vector<double> azimuthal_breaks(const Vec<3, double>& x, double u, double s, const std::vector<double>& radii,
                                     const std::vector<std::pair<int, double>>& faces, const Domain<3>& domain) {
  const double two_pi = 2 * std::numbers::pi;
  std::vector<double> azimuth{0, std::numbers::pi / 2, std::numbers::pi, 3 * std::numbers::pi / 2, two_pi};
  const auto add_angle = [&](double phi) {
    while (phi < 0) phi += two_pi;
    while (phi > two_pi) phi -= two_pi;
    azimuth.push_back(phi);
  };
  for (const auto& [a, da] : faces)
    for (const auto& [b, db] : faces) {
      if (a == 0 && b == 1) {
        add_angle(std::atan2(db, da));
        add_angle(std::atan2(db, da) + std::numbers::pi);
      } else if (a < 2 && b == 2 && s > 0) {
        const double c = u * da / (s * db);  // cos(phi) (a = x) or sin(phi) (a = y)
        if (std::fabs(c) > 1) continue;
        if (a == 0) {
          add_angle(std::acos(c));
          add_angle(-std::acos(c));
        } else {
          add_angle(std::asin(c));
          add_angle(std::numbers::pi - std::asin(c));
        }
      }
    }
  for (const double rho : radii)
    for (int a = 0; a < 2; ++a)
      for (const double face : {domain.lo[a], domain.hi[a]}) {
        const double c = (face - x[a]) / (rho * s);
        if (!(std::fabs(c) < 1)) continue;
        const double base = a == 0 ? std::acos(c) : std::asin(c);
        for (const double phi : a == 0 ? std::vector<double>{base, two_pi - base}
                                       : std::vector<double>{base < 0 ? base + two_pi : base, std::numbers::pi - base})
          azimuth.push_back(std::clamp(phi, 0.0, two_pi));
      }
  return azimuth;
}

/// The radial integral along direction e: pieces split at knots, at the box exit and at
/// interface crossings (and at the ray's own knots); Gauss-Legendre 10 and 20 on each piece.
template <int Dim>
void radial(const Vec<Dim, double>& x, const Vec<Dim, double>& e, double radius, std::span<const double> knots,
            const RayKnots<Dim>& ray_knots, const Domain<Dim>& d, const Integrand<Dim>& f, std::size_t n,
            std::vector<double>& out, std::vector<double>& err) {
  out.assign(n, 0);
  err.assign(n, 0);
  // Where the ray leaves the box.
  double rmax = radius;
  for (int a = 0; a < Dim; ++a) {
    if (e[a] > 0) rmax = std::min(rmax, (d.hi[a] - x[a]) / e[a]);
    else if (e[a] < 0) rmax = std::min(rmax, (d.lo[a] - x[a]) / e[a]);
  }
  if (!(rmax > 0)) return;
  std::vector<double> breaks{0, rmax};
  for (const double k : knots)
    if (k < rmax) breaks.push_back(k);
  if (ray_knots) {
    std::vector<double> own;
    ray_knots(e, rmax, own);
    for (const double k : own)
      if (k > 0 && k < rmax) breaks.push_back(k);
  }
  std::vector<std::pair<double, double>> inside;  // radii inside the interface region
  if (d.interface) {
    const Vec<Dim, Real> a = x.template cast<Real>();
    const Vec<Dim, Real> b = (x + rmax * e).template cast<Real>();
    for (const auto& [t0, t1] : d.interface->inside_intervals(a, b)) {
      inside.emplace_back(static_cast<double>(t0) * rmax, static_cast<double>(t1) * rmax);
      breaks.push_back(static_cast<double>(t0) * rmax);
      breaks.push_back(static_cast<double>(t1) * rmax);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  const auto& gl = gauss_legendre();
  std::vector<double> coarse(n), fine(n);
  for (std::size_t p = 0; p + 1 < breaks.size(); ++p) {
    const double r0 = std::max(breaks[p], 0.0), r1 = std::min(breaks[p + 1], rmax);
    if (!(r1 > r0)) continue;
    int side = 0;
    if (d.interface) {
      const double mid = (r0 + r1) / 2;
      for (const auto& [a, b] : inside) side = side || (mid >= a && mid <= b);
    }
    const auto rule = [&](const gsl_integration_glfixed_table* t, std::vector<double>& acc) {
      std::fill(acc.begin(), acc.end(), 0.0);
      std::vector<double> values(n);
      for (std::size_t i = 0; i < t->n; ++i) {
        double r, w;
        gsl_integration_glfixed_point(r0, r1, i, &r, &w, t);
        std::fill(values.begin(), values.end(), 0.0);
        f(Vec<Dim, double>(r * e), side, values);
        const double jac = w * std::pow(r, Dim - 1);
        for (std::size_t c = 0; c < n; ++c) acc[c] += jac * values[c];
      }
    };
    rule(gl.coarse, coarse);
    rule(gl.fine, fine);
    for (std::size_t c = 0; c < n; ++c) {
      out[c] += fine[c];
      err[c] += std::fabs(fine[c] - coarse[c]);
    }
  }
}

}  // namespace

template <int Dim>
int Domain<Dim>::side(const Vec<Dim, double>& y) const {
  return interface ? interface->side(y.template cast<Real>()) : 0;
}

template <int Dim>
VectorIntegral integrate_ball(const Vec<Dim, double>& x, double radius, std::span<const double> knots,
                              const Domain<Dim>& domain, std::size_t n, const Integrand<Dim>& f, const Tolerance& tol,
                              const Kinks<Dim>& kinks) {
  (void)kHandlerOff;
  const RayKnots<Dim>& ray_knots = kinks.along_rays;
  for (int a = 0; a < Dim; ++a)
    if (!(x[a] >= domain.lo[a] && x[a] <= domain.hi[a]))
      throw InputError("quadrature: the evaluation point is outside the domain box");
  if (domain.interface && domain.interface->type() == "crack")
    throw InputError("quadrature: continuous forms with a crack (visibility) are not supported");
  VectorIntegral result;
  result.report.requested = tol;
  std::vector<double> radial_error(n, 0);
  std::vector<double> rv, re;
  const auto ray = [&](const Vec<Dim, double>& e) {
    radial<Dim>(x, e, radius, knots, ray_knots, domain, f, n, rv, re);
    ++result.report.rays;
    for (std::size_t c = 0; c < n; ++c) radial_error[c] = std::max(radial_error[c], re[c]);
    return rv;
  };
  if constexpr (Dim == 1) {
    result.value.assign(n, 0);
    result.error.assign(n, 0);
    for (const double s : {1.0, -1.0}) {
      const auto v = ray(Vec<1, double>(s));
      for (std::size_t c = 0; c < n; ++c) result.value[c] += v[c];
    }
  } else if constexpr (Dim == 2) {
    const auto g = [&](double theta) { return ray(Vec<2, double>(std::cos(theta), std::sin(theta))); };
    auto breaks = angular_breaks(x, radius, knots, domain);
    for (const auto& y : kinks.directions) {
      const Vec<2, double> v = y - x;
      if (v[0] == 0 && v[1] == 0) continue;
      const double a = std::atan2(v[1], v[0]);
      breaks.push_back(a < 0 ? a + 2 * std::numbers::pi : a);
    }
    integrate_components(g, n, breaks, tol, "angular integral", result.value, result.error, result.report);
  } else {
    // u = cos(polar angle) in [-1, 1] outside, azimuth in [0, 2 pi] inside.
    std::vector<double> radii(knots.begin(), knots.end());
    radii.push_back(radius);
    const auto faces = faces_within(x, radius, domain);
    const auto middle = [&](double u) {
      const double s = std::sqrt(std::max(0.0, 1 - u * u));
      const auto g = [&](double phi) { return ray(Vec<3, double>(s * std::cos(phi), s * std::sin(phi), u)); };
      std::vector<double> v, e;
      integrate_components(g, n, azimuthal_breaks(x, u, s, radii, faces, domain), tol, "azimuthal integral", v, e,
                           result.report);
      return v;
    };
    integrate_components(middle, n, polar_breaks(x, radii, faces, domain), tol, "polar integral", result.value,
                         result.error, result.report);
  }
  // The radial rules' own error, integrated over the directions (bounded by the sphere's measure).
  const double measure = Dim == 1 ? 2 : Dim == 2 ? 2 * std::numbers::pi : 4 * std::numbers::pi;
  for (std::size_t c = 0; c < n; ++c) result.error[c] += measure * radial_error[c];
  return result;
}

ScalarIntegral integrate_1d(const std::function<double(double)>& f, std::vector<double> points, const Tolerance& tol) {
  (void)kHandlerOff;
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  struct Ctx {
    const std::function<double(double)>* f;
    static double call(double t, void* p) { return (*static_cast<Ctx*>(p)->f)(t); }
  } ctx{&f};
  gsl_function fn{&Ctx::call, &ctx};
  Workspace ws;
  ScalarIntegral out;
  out.status = gsl_integration_qagp(&fn, points.data(), points.size(), tol.absolute, tol.relative, kLimit, ws.w, &out.value,
                                    &out.error);
  if (out.status != GSL_SUCCESS) out.message = gsl_strerror(out.status);
  return out;
}

template struct Domain<1>;
template struct Domain<2>;
template struct Domain<3>;
template VectorIntegral integrate_ball<1>(const Vec<1, double>&, double, std::span<const double>, const Domain<1>&, std::size_t, const Integrand<1>&, const Tolerance&, const Kinks<1>&);
template VectorIntegral integrate_ball<2>(const Vec<2, double>&, double, std::span<const double>, const Domain<2>&, std::size_t, const Integrand<2>&, const Tolerance&, const Kinks<2>&);
template VectorIntegral integrate_ball<3>(const Vec<3, double>&, double, std::span<const double>, const Domain<3>&, std::size_t, const Integrand<3>&, const Tolerance&, const Kinks<3>&);

}  // namespace mfv::quadrature
