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
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/output.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/quadrature/integrate.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mfv::quadrature {

/// A field by side: f(y, side) and its gradient.
template <int Dim>
struct Field {
  std::function<double(const Vec<Dim, double>&, int)> value;
  std::function<Vec<Dim, double>(const Vec<Dim, double>&, int)> gradient;
};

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

/// The truncated kernel moments at x: int W (y - x)^a dy over the support within the domain,
/// for every |a| <= order (canonical order), physical units.
template <int Dim>
VectorIntegral kernel_moments(const Kernel& kernel, double h, const Domain<Dim>& domain, const Vec<Dim, double>& x, int order,
                              const Tolerance& tol);

}  // namespace mfv::quadrature
