// Internal: exact rationals for the geometry (CGAL's Exact_rational, GMP's mpq through Boost).
#pragma once

#include "mfv/geometry/interface.hpp"

#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>

namespace mfv::geometry::detail {

using Q = CGAL::Exact_rational;
using EK = CGAL::Simple_cartesian<Q>;

/// The exact value of a long double (its 64-bit mantissa split into two doubles: exact).
inline Q exact(Real x) {
  const double hi = static_cast<double>(x);
  const double lo = static_cast<double>(x - static_cast<Real>(hi));
  return Q(hi) + Q(lo);
}

/// A long double close to q (two rounds of double: about 106 bits, then one rounding).
inline Real approx(const Q& q) {
  const double hi = CGAL::to_double(q);
  const double lo = CGAL::to_double(q - Q(hi));
  return static_cast<Real>(hi) + static_cast<Real>(lo);
}

inline EK::Point_2 point(const Vec<2, Real>& x) { return {exact(x[0]), exact(x[1])}; }
inline EK::Point_3 point(const Vec<3, Real>& x) { return {exact(x[0]), exact(x[1]), exact(x[2])}; }

inline Vec<2, Real> vec(const EK::Point_2& p) { return {approx(p.x()), approx(p.y())}; }
inline Vec<3, Real> vec(const EK::Point_3& p) { return {approx(p.x()), approx(p.y()), approx(p.z())}; }

/// Sorted, merged parameter intervals from sorted breakpoints, keeping the pieces whose
/// midpoint satisfies `inside` (an exact test on the midpoint).
template <typename Inside>
std::vector<std::pair<Real, Real>> intervals_from_breaks(std::vector<Q> breaks, Inside&& inside) {
  breaks.push_back(Q(0));
  breaks.push_back(Q(1));
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  std::vector<std::pair<Real, Real>> out;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    if (breaks[k] < Q(0) || breaks[k + 1] > Q(1)) continue;
    const Q mid = (breaks[k] + breaks[k + 1]) / 2;
    if (!inside(mid)) continue;
    const Real t0 = approx(breaks[k]), t1 = approx(breaks[k + 1]);
    if (!out.empty() && out.back().second == t0) out.back().second = t1;
    else out.emplace_back(t0, t1);
  }
  return out;
}

}  // namespace mfv::geometry::detail
