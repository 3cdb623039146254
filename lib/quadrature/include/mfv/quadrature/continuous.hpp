// Continuous versions of the schemes: the same formulas as in mfv/schemes/scheme.hpp with the
// particle sums replaced by integrals over the support ball within the domain (the kernel
// approximation), split by sides as the discrete schemes split their neighbour sets:
//   sph        value int_N f W, gradient int_N (f - f(x)) grad_x W
//   shepard    int_N f W / int_N W
//   cspm       shepard; B g = int_N (f - f(x)) grad W, B = int_N grad W (y - x)^T
//   dsph       [int_S f W + f(x) int_O W] / int_N W;  B over N, int_S (f - f(x)) grad W + int_O ((y - x).g) grad W
//   dsph-fixed shepard and cspm over S
//   rsphK      moment matching over N; rdsphK over S
//   sph-sym    int_N (f + f(x)) grad_x W;  sph-laplacian  int_N (f - f(x)) lap W
//   brookshaw  2 int_N (f(x) - f) (x - y) . grad_x W / |x - y|^2   (morris: + (0.1 h)^2)
//   fatehi-manzari  Bhat : int_N 2 e grad_x W^T [(f(x) - f) / |x - y| - e . g], e = (x - y) / |x - y|,
//              g the cspm gradient, Bhat exact for quadratics
// S is the part of the support on the evaluation point's side, O the rest. Fields are any
// functions with their exact gradient (the DSPH prior). Double precision (GSL).
//
// With a smoothing length that varies in space (SmoothingField), W above is the pair kernel of
// the field's mode between x and y, the continuous limit of per-particle h_j = h(x_j)
// (mfv/core/smoothing.hpp): gather W(y - x, h(x)), scatter W(y - x, h(y)), mean
// W(y - x, (h(x) + h(y)) / 2), average the half sum of gather and scatter; gradients are
// grad_x with h held fixed, as in the discrete stencils, and h in the formulas is h(x).
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/output.hpp"
#include "mfv/core/smoothing.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/quadrature/integrate.hpp"

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mfv::quadrature {

/// A field by side: f(y, side) and its gradient.
template <int Dim>
struct Field {
  std::function<double(const Vec<Dim, double>&, int)> value;
  std::function<Vec<Dim, double>(const Vec<Dim, double>&, int)> gradient;
};

/// The smoothing length of a continuous form: h as a field of position and the pair-kernel mode.
/// Contract: h(y) > 0 and finite on the domain box; bound(lo, hi) >= h on the box [lo, hi] (how
/// far the support can reach); breaks are the planes (axis, coordinate) where h is not smooth.
/// The support's edge along each ray is found by scanning and bisection (kSupportScan points),
/// which resolves it when kappa |grad h| < 1 (kappa the kernel's support in units of h: then a
/// ray crosses the edge once, the usual condition on a smoothing-length field).
template <int Dim>
struct SmoothingField {
  std::function<double(const Vec<Dim, double>&)> h;
  std::function<double(const Vec<Dim, double>&, const Vec<Dim, double>&)> bound;
  std::vector<std::pair<int, double>> breaks;
  HMode mode = HMode::gather;

  /// One h everywhere (every mode is then gather's kernel).
  static SmoothingField uniform(double h) {
    return {[h](const Vec<Dim, double>&) { return h; }, [h](const Vec<Dim, double>&, const Vec<Dim, double>&) { return h; }, {},
            HMode::gather};
  }
};

/// Points per ray at which the support's edge is scanned for before it is bisected.
inline constexpr int kSupportScan = 32;

template <int Dim>
struct ContinuousResult {
  std::vector<Output<Dim>> outputs;
  std::vector<double> values;
  std::vector<double> errors;  ///< estimated absolute error of each value from the integrals' errors
  double cond = 1;             ///< 1-norm condition number of the scaled system (largest)
  bool singular = false;
  Report report;               ///< quadrature status (requested tolerance, worst GSL status)
};

/// Evaluates a scheme's continuous form at x (inside the domain box). The scheme is a built-in
/// name (sph, shepard, cspm, dsph, dsph-fixed, rsph1..3, rdsph1..3, sph-sym, brookshaw, morris,
/// fatehi-manzari, and sph-laplacian: sph's own Laplacian); InputError otherwise, and
/// UnsupportedError when the kernel is not smooth enough.
/// side_of_x: the evaluation point's side when it is known (a particle's label); by default the
/// interface classifies x itself (in double, which can flip a point that lies within rounding of
/// the interface, such as a particle placed on it).
template <int Dim>
ContinuousResult<Dim> continuous_evaluate(const std::string& scheme, const Kernel& kernel, double h, const Domain<Dim>& domain,
                                          const Vec<Dim, double>& x, const Field<Dim>& field, const Tolerance& tol,
                                          std::optional<int> side_of_x = std::nullopt);

/// The same with a smoothing length that varies in space. h_of_x: the evaluation point's own h
/// when it is not the field's there (a particle's h_i: the continuous limit of its stencil).
/// Gather mode is the uniform form at h_of_x (or h(x)), bit for bit; InputError when that is not
/// positive or the support's reach does not settle (kappa |grad h| >= 1).
template <int Dim>
ContinuousResult<Dim> continuous_evaluate(const std::string& scheme, const Kernel& kernel, const SmoothingField<Dim>& smoothing,
                                          const Domain<Dim>& domain, const Vec<Dim, double>& x, const Field<Dim>& field,
                                          const Tolerance& tol, std::optional<int> side_of_x = std::nullopt,
                                          std::optional<double> h_of_x = std::nullopt);

/// The truncated kernel moments at x: int W (y - x)^a dy over the support within the domain,
/// for every |a| <= order (canonical order), physical units.
template <int Dim>
VectorIntegral kernel_moments(const Kernel& kernel, double h, const Domain<Dim>& domain, const Vec<Dim, double>& x, int order,
                              const Tolerance& tol);

}  // namespace mfv::quadrature
