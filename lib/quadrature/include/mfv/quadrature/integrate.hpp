// Adaptive quadrature (GSL) over a support ball cut by the domain box and split by an interface.
//
// Integrals over B(x, R) intersected with a closed box are written in polar (spherical)
// coordinates about x: an angular integral of radial integrals along rays. Along a ray the
// integrand is split at the kernel knots (radii where the profile changes piece), where the ray
// leaves the box, and where it crosses the interface; on each piece a Gauss-Legendre rule of 10
// and of 20 points (GSL's glfixed tables) gives the value and an error estimate (the kernel
// pieces are polynomials in r, so both are exact for most integrands). The angular integrals are
// GSL's adaptive Gauss-Kronrod rules (qagp with breakpoints at the directions of box corners and
// of the circles' crossings with box edges in 2D; nested qag in 3D), one per component, on a
// memoised vector integrand; where qagp fails (rounding, too many subdivisions) GSL's CQUAD is
// tried on the same pieces, and counted. GSL's aborting error handler is off; every status is
// checked and the worst is reported with the values.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/geometry/interface.hpp"

#include <functional>
#include <span>
#include <string>
#include <vector>

namespace mfv::quadrature {

/// Requested accuracy of each angular integral: |error| <= max(absolute, relative |value|). The
/// continuous schemes and kernel_moments apply `absolute` to the dimensionless moments (scaled by
/// h^d internally); an absolute floor is needed because many moments vanish by symmetry, and GSL
/// reports a rounding failure when it is below about 1e-14 of the integrals' scale.
struct Tolerance {
  double relative = 1e-12;
  double absolute = 1e-14;
};

/// How the integration went: the worst GSL status met (0 = GSL_SUCCESS), where and why.
struct Report {
  int status = 0;
  std::string message;
  Tolerance requested;
  std::size_t rays = 0;  ///< radial integrals evaluated
  /// Integrals for which GSL reported rounding (GSL_EROUND) with an error estimate within ten
  /// times the request: at the rounding floor, accepted and counted here.
  std::size_t rounding_limited = 0;
  /// Integrals where the Gauss-Kronrod rule (qagp) failed and GSL's CQUAD met the tolerance.
  std::size_t fallbacks = 0;
  bool ok() const { return status == 0; }
};

/// The integration domain: a closed box, optionally with an interface whose closed region is
/// side 1 (a region interface: half-space, sphere, polygon, mesh; cracks are not supported).
template <int Dim>
struct Domain {
  Vec<Dim, double> lo, hi;
  const geometry::Interface<Dim>* interface = nullptr;
  /// Side of a point: the interface's, or 0.
  int side(const Vec<Dim, double>& y) const;
};

/// A vector integrand: adds the components at offset r = y - x (with y's side) to out.
template <int Dim>
using Integrand = std::function<void(const Vec<Dim, double>& r, int side, std::span<double> out)>;

/// More radii where the integrand is not smooth along one ray, for supports that are not balls
/// (a smoothing length that varies in space): appends to `radii` the radii in (0, rmax) along the
/// unit direction e.
template <int Dim>
using RayKnots = std::function<void(const Vec<Dim, double>& e, double rmax, std::vector<double>& radii)>;

/// Where an integrand whose support is not a ball is not smooth: each ray's own radii, and (2D)
/// points whose directions from x are kinks of the angular integrand (where the support's edge
/// meets a box edge or a break of the smoothing length).
template <int Dim>
struct Kinks {
  RayKnots<Dim> along_rays;
  std::vector<Vec<Dim, double>> directions;
};

struct VectorIntegral {
  std::vector<double> value, error;  ///< per component: integral and estimated absolute error
  Report report;
};

/// The integral over { y : |y - x| < radius } within the domain of f, n components. knots are
/// radii (0 < knot < radius) where the integrand is not smooth; kinks, when given, adds each
/// ray's own radii and (2D) angular breaks (3D: the angular rules meet those kinks adaptively).
/// Throws InputError when x is outside the domain box or the interface is a crack.
template <int Dim>
VectorIntegral integrate_ball(const Vec<Dim, double>& x, double radius, std::span<const double> knots,
                              const Domain<Dim>& domain, std::size_t n_components, const Integrand<Dim>& f,
                              const Tolerance& tol, const Kinks<Dim>& kinks = {});

/// A one-dimensional adaptive integral of a smooth function with breakpoints (GSL qagp), for the
/// kernel checks: returns value, error and status.
struct ScalarIntegral {
  double value = 0, error = 0;
  int status = 0;
  std::string message;
};
ScalarIntegral integrate_1d(const std::function<double(double)>& f, std::vector<double> breakpoints, const Tolerance& tol);

}  // namespace mfv::quadrature
