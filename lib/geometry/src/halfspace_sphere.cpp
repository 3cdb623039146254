// Half-spaces and spheres: exact rational side tests, no CGAL kernel needed.
#include "exact.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <numbers>

namespace mfv::geometry {

namespace {

using detail::exact;
using detail::Q;

template <int Dim>
std::string point_text(const Vec<Dim, Real>& x) {
  std::string s = "(";
  for (int a = 0; a < Dim; ++a) s += (a ? ", " : "") + format_roundtrip(x[a]);
  return s + ")";
}

template <int Dim>
class HalfSpace final : public Interface<Dim> {
 public:
  HalfSpace(const Vec<Dim, Real>& n, Real offset) : n_(n), offset_(offset) {
    for (int a = 0; a < Dim; ++a) qn_[a] = exact(n[a]);
    qoffset_ = exact(offset);
  }
  std::string type() const override { return "halfspace"; }
  std::string describe() const override { return "half-space n.x >= " + format_roundtrip(offset_) + ", n = " + point_text<Dim>(n_); }
  int side(const Vec<Dim, Real>& x) const override {
    Q dot = 0;
    for (int a = 0; a < Dim; ++a) dot += qn_[a] * exact(x[a]);
    return dot >= qoffset_ ? 1 : 0;
  }
  bool blocks(const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) const override { return side(a) != side(b); }
  std::vector<std::pair<Real, Real>> inside_intervals(const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) const override {
    // g(t) = n.(a + t (b - a)) - offset, linear: the break is its root.
    Q ga = -qoffset_, slope = 0;
    for (int k = 0; k < Dim; ++k) {
      ga += qn_[k] * exact(a[k]);
      slope += qn_[k] * (exact(b[k]) - exact(a[k]));
    }
    std::vector<Q> breaks;
    if (slope != 0) breaks.push_back(-ga / slope);
    return detail::intervals_from_breaks(breaks, [&](const Q& t) { return ga + t * slope >= 0; });
  }
  std::vector<Vec<Dim, Real>> circle_crossings(const Vec<Dim, Real>& c, Real r) const override {
    if constexpr (Dim != 2) return {};
    else {
      // The line n.y = offset meets |y - c| = r where the foot of c plus or minus the chord's half.
      const Real nn = n_.squaredNorm(), dist = (offset_ - n_.dot(c)) / std::sqrt(nn);
      if (std::fabs(dist) >= r) return {};
      const Vec<2, Real> u = n_ / std::sqrt(nn), t(-u[1], u[0]);
      const Vec<2, Real> foot = c + dist * u;
      const Real half = std::sqrt(r * r - dist * dist);
      return {foot + half * t, foot - half * t};
    }
  }
  std::vector<Vec<Dim, Real>> points_on(Real spacing, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi) const override {
    // Grid points of the box projected along the normal's largest component onto the plane.
    int axis = 0;
    for (int a = 1; a < Dim; ++a)
      if (std::fabs(n_[a]) > std::fabs(n_[axis])) axis = a;
    std::vector<Vec<Dim, Real>> out;
    std::array<int, 3> count{1, 1, 1};
    for (int a = 0; a < Dim; ++a)
      if (a != axis) count[static_cast<std::size_t>(a)] = static_cast<int>(std::floor((hi[a] - lo[a]) / spacing)) + 1;
    for (int i = 0; i < count[0]; ++i)
      for (int j = 0; j < count[1]; ++j)
        for (int k = 0; k < count[2]; ++k) {
          const int idx[3] = {i, j, k};
          Vec<Dim, Real> x;
          Real rest = offset_;
          for (int a = 0; a < Dim; ++a)
            if (a != axis) {
              x[a] = lo[a] + idx[a] * spacing;
              rest -= n_[a] * x[a];
            }
          x[axis] = rest / n_[axis];
          if (x[axis] >= lo[axis] && x[axis] <= hi[axis]) out.push_back(x);
        }
    return out;
  }

 private:
  Vec<Dim, Real> n_;
  Real offset_;
  std::array<Q, Dim> qn_;
  Q qoffset_;
};

template <int Dim>
class Sphere final : public Interface<Dim> {
 public:
  Sphere(const Vec<Dim, Real>& c, Real r) : c_(c), r_(r) {
    for (int a = 0; a < Dim; ++a) qc_[a] = exact(c[a]);
    qr2_ = exact(r) * exact(r);
  }
  std::string type() const override { return "sphere"; }
  std::string describe() const override { return "sphere |x - c| <= " + format_roundtrip(r_) + ", c = " + point_text<Dim>(c_); }
  int side(const Vec<Dim, Real>& x) const override {
    Q d2 = 0;
    for (int a = 0; a < Dim; ++a) {
      const Q d = exact(x[a]) - qc_[a];
      d2 += d * d;
    }
    return d2 <= qr2_ ? 1 : 0;
  }
  bool blocks(const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) const override { return side(a) != side(b); }
  std::vector<std::pair<Real, Real>> inside_intervals(const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) const override {
    // |a - c + t (b - a)|^2 <= r^2: a quadratic; roots in long double, midpoints tested exactly.
    Real qa = 0, qb = 0, qc = -r_ * r_;
    for (int k = 0; k < Dim; ++k) {
      const Real d = b[k] - a[k], e = a[k] - c_[k];
      qa += d * d;
      qb += 2 * d * e;
      qc += e * e;
    }
    std::vector<Q> breaks;
    const Real disc = qb * qb - 4 * qa * qc;
    if (qa > 0 && disc > 0) {
      const Real s = std::sqrt(disc);
      const Real q = -Real(0.5) * (qb + (qb >= 0 ? s : -s));  // stable roots
      breaks.push_back(exact(q / qa));
      if (q != 0) breaks.push_back(exact(qc / q));
    }
    return detail::intervals_from_breaks(breaks, [&](const Q& t) {
      Q d2 = 0;
      for (int k = 0; k < Dim; ++k) {
        const Q x = exact(a[k]) + t * (exact(b[k]) - exact(a[k])) - qc_[k];
        d2 += x * x;
      }
      return d2 <= qr2_;
    });
  }
  std::vector<Vec<Dim, Real>> circle_crossings(const Vec<Dim, Real>& p, Real r) const override {
    if constexpr (Dim != 2) return {};
    else {
      std::vector<Vec<2, Real>> out;
      const Vec<2, Real> d = c_ - p;
      const Real dist = d.norm();
      if (dist == 0) return out;
      const Vec<2, Real> u = d / dist, t(-u[1], u[0]);
      // Circle-circle intersection.
      if (dist < r + r_ && dist > std::fabs(r - r_)) {
        const Real a = (r * r - r_ * r_ + dist * dist) / (2 * dist), b = std::sqrt(std::max(Real(0), r * r - a * a));
        out.push_back(p + a * u + b * t);
        out.push_back(p + a * u - b * t);
      }
      // Tangent points seen from p (rays grazing the circle).
      if (dist > r_) {
        const Real a = dist - r_ * r_ / dist, b = r_ * std::sqrt(dist * dist - r_ * r_) / dist;
        out.push_back(p + a * u + b * t);
        out.push_back(p + a * u - b * t);
      }
      return out;
    }
  }
  std::vector<Vec<Dim, Real>> points_on(Real spacing, const Vec<Dim, Real>&, const Vec<Dim, Real>&) const override {
    std::vector<Vec<Dim, Real>> out;
    const Real pi = std::numbers::pi_v<Real>;
    if constexpr (Dim == 1) {
      out.push_back(Vec<1, Real>(c_[0] - r_));
      out.push_back(Vec<1, Real>(c_[0] + r_));
    } else if constexpr (Dim == 2) {
      const int n = std::max(8, static_cast<int>(std::ceil(2 * pi * r_ / spacing)));
      for (int k = 0; k < n; ++k) {
        const Real phi = 2 * pi * k / n;
        out.push_back(Vec<2, Real>(c_[0] + r_ * std::cos(phi), c_[1] + r_ * std::sin(phi)));
      }
    } else {
      // Fibonacci points, about one per spacing^2 of surface.
      const int n = std::max(12, static_cast<int>(std::ceil(4 * pi * r_ * r_ / (spacing * spacing))));
      const Real golden = pi * (3 - std::sqrt(Real(5)));
      for (int k = 0; k < n; ++k) {
        const Real z = 1 - 2 * (k + Real(0.5)) / n, rho = std::sqrt(1 - z * z), phi = golden * k;
        out.push_back(Vec<3, Real>(c_[0] + r_ * rho * std::cos(phi), c_[1] + r_ * rho * std::sin(phi), c_[2] + r_ * z));
      }
    }
    return out;
  }

 private:
  Vec<Dim, Real> c_;
  Real r_;
  std::array<Q, Dim> qc_;
  Q qr2_;
};

}  // namespace

template <int Dim>
std::unique_ptr<Interface<Dim>> make_halfspace(const Vec<Dim, Real>& normal, Real offset) {
  if (!normal.allFinite() || normal.squaredNorm() == 0 || !std::isfinite(offset))
    throw InputError("half-space: the normal must be finite and non-zero, the offset finite");
  return std::make_unique<HalfSpace<Dim>>(normal, offset);
}

template <int Dim>
std::unique_ptr<Interface<Dim>> make_sphere(const Vec<Dim, Real>& centre, Real radius) {
  if (!centre.allFinite() || !(radius > 0) || !std::isfinite(radius))
    throw InputError("sphere: the centre must be finite and the radius positive and finite");
  return std::make_unique<Sphere<Dim>>(centre, radius);
}

template std::unique_ptr<Interface<1>> make_halfspace<1>(const Vec<1, Real>&, Real);
template std::unique_ptr<Interface<2>> make_halfspace<2>(const Vec<2, Real>&, Real);
template std::unique_ptr<Interface<3>> make_halfspace<3>(const Vec<3, Real>&, Real);
template std::unique_ptr<Interface<1>> make_sphere<1>(const Vec<1, Real>&, Real);
template std::unique_ptr<Interface<2>> make_sphere<2>(const Vec<2, Real>&, Real);
template std::unique_ptr<Interface<3>> make_sphere<3>(const Vec<3, Real>&, Real);

}  // namespace mfv::geometry
