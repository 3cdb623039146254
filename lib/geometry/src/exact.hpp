// Internal: exact rationals for the geometry (CGAL's Exact_rational, GMP's mpq through Boost).
#pragma once

#include "mfv/geometry/interface.hpp"

#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mfv::geometry::detail {

using Q = CGAL::Exact_rational;
using EK = CGAL::Simple_cartesian<Q>;

/// The exact value of a finite long double. Inside double's normal range the 64-bit mantissa is
/// split into two doubles (both exact); outside it (|x| > DBL_MAX / 2 or below 2^-900, where the
/// double parts would overflow to infinity, which GMP refuses with SIGFPE, or lose bits in
/// underflow) the mantissa is taken as two 32-bit integers and scaled by a power of two.
/// tests/fuzz/fuzz_polygon_csv found the overflow: a polygon vertex y = 1E777 killed mfverify.
inline Q exact(Real x) {
  const Real ax = std::fabs(x);
  if (ax == 0) return Q(0);
  if (ax <= static_cast<Real>(std::numeric_limits<double>::max()) / 2 && ax >= std::ldexp(Real(1), -900)) {
    const double hi = static_cast<double>(x);
    const double lo = static_cast<double>(x - static_cast<Real>(hi));
    return Q(hi) + Q(lo);
  }
  int e = 0;
  const Real m = std::frexp(ax, &e);                // ax = m 2^e, 0.5 <= m < 1
  const Real top = std::floor(std::ldexp(m, 32));  // the first 32 mantissa bits
  const Real bottom = std::ldexp(std::ldexp(m, 32) - top, 32);  // the other 32, an integer
  Q q = Q(static_cast<double>(top)) * Q(4294967296.0) + Q(static_cast<double>(bottom));  // m 2^64
  // times 2^(e - 64), in steps that double represents exactly
  for (int k = e - 64; k != 0;) {
    const int step = k > 0 ? std::min(k, 1000) : std::max(k, -1000);
    q *= Q(std::ldexp(1.0, step));
    k -= step;
  }
  return x < 0 ? -q : q;
}

/// A long double close to q (two rounds of double: about 106 bits, then one rounding), for every
/// q in long double's range. Outside double's normal range q is first scaled by powers of two
/// (exact) into it: a double part that overflowed to infinity would make Q(hi) a GMP invalid
/// operation (SIGFPE). tests/fuzz/fuzz_mesh found it: an OFF vertex 7.7E790 in the message of a
/// degenerate face killed mfverify.
inline Real approx(const Q& q) {
  if (q == Q(0)) return 0;
  const double lower = std::ldexp(1.0, -900), upper = std::numeric_limits<double>::max() / 2;
  // Steps of 2^1000 cannot jump over [2^-900, DBL_MAX / 2] (wider than 1900 binary orders); long
  // double spans fewer than 33,000, so 40 steps reach the range from anything it can hold.
  const Q* v = &q;  // q itself while in range (the common case: no copy)
  Q scaled;
  int e = 0;
  double hi = CGAL::to_double(q);
  for (int k = 0; !(std::fabs(hi) >= lower && std::fabs(hi) <= upper); ++k) {
    if (k == 40) {  // beyond long double's range (not reached from long double inputs)
      const Real magnitude = e > 0 ? std::numeric_limits<Real>::infinity() : Real(0);
      return q < Q(0) ? -magnitude : magnitude;
    }
    const bool down = !(std::fabs(hi) < upper);  // too large (or infinite)
    scaled = *v * Q(std::ldexp(1.0, down ? -1000 : 1000));
    v = &scaled;
    e += down ? 1000 : -1000;
    hi = CGAL::to_double(*v);
  }
  const double lo = CGAL::to_double(*v - Q(hi));
  return std::ldexp(static_cast<Real>(hi) + static_cast<Real>(lo), e);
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
