#include "mfv/verify/checks/sides.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/geometry/interface.hpp"

#include <boost/multiprecision/cpp_int.hpp>
#include <fmt/format.h>

#include <array>
#include <cmath>

namespace mfv::verify {

namespace {

using Q = boost::multiprecision::cpp_rational;
using Z = boost::multiprecision::cpp_int;

/// The exact value of a finite long double: its 64-bit mantissa times a power of two.
Q rational(Real x) {
  if (x == 0) return Q(0);
  int e = 0;
  const Real m = std::frexp(std::fabs(x), &e);  // |x| = m 2^e, 0.5 <= m < 1
  const auto mantissa = static_cast<unsigned long long>(std::ldexp(m, 64));
  Z num(mantissa), den(1);
  const int shift = e - 64;
  if (shift >= 0) num <<= shift;
  else den <<= -shift;
  Q q(num, den);
  return x < 0 ? Q(-q) : q;
}

/// The predicate's answer for one point: its side, and whether it lies exactly on the interface.
/// ambiguous: the definition allows either side (a crack's equally near segments disagreeing).
struct Verdict {
  int side = 0;
  bool on = false, ambiguous = false;
};

template <int Dim>
using QPoint = std::array<Q, Dim>;

template <int Dim>
QPoint<Dim> rational_point(const std::vector<Real>& v) {
  QPoint<Dim> p;
  for (int a = 0; a < Dim; ++a) p[static_cast<std::size_t>(a)] = rational(v[static_cast<std::size_t>(a)]);
  return p;
}

Q cross2(const QPoint<2>& p, const QPoint<2>& q, const QPoint<2>& x) {
  return (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0]);
}

bool on_segment(const QPoint<2>& p, const QPoint<2>& q, const QPoint<2>& x) {
  if (cross2(p, q, x) != 0) return false;
  for (int a = 0; a < 2; ++a)
    if (x[a] < std::min(p[a], q[a]) || x[a] > std::max(p[a], q[a])) return false;
  return true;
}

Verdict polygon_side(const std::vector<QPoint<2>>& v, const QPoint<2>& x) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (on_segment(v[k], v[(k + 1) % v.size()], x)) return {1, true, false};
  bool inside = false;  // crossing number of the ray x + t (1, 0), t > 0, half-open in y
  for (std::size_t k = 0; k < v.size(); ++k) {
    const auto& p = v[k];
    const auto& q = v[(k + 1) % v.size()];
    if ((p[1] > x[1]) != (q[1] > x[1])) {
      const Q xi = p[0] + (x[1] - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
      if (x[0] < xi) inside = !inside;
    }
  }
  return {inside ? 1 : 0, false, false};
}

Verdict crack_side(const std::vector<QPoint<2>>& v, const QPoint<2>& x) {
  Q best = -1;
  int side = 1;
  bool ambiguous = false, on = false;
  for (std::size_t k = 0; k + 1 < v.size(); ++k) {
    const auto& p = v[k];
    const auto& q = v[k + 1];
    const Q ex = q[0] - p[0], ey = q[1] - p[1];
    Q t = ((x[0] - p[0]) * ex + (x[1] - p[1]) * ey) / (ex * ex + ey * ey);
    if (t < 0) t = 0;
    if (t > 1) t = 1;
    const Q dx = x[0] - (p[0] + t * ex), dy = x[1] - (p[1] + t * ey);
    const Q d2 = dx * dx + dy * dy;
    const Q c = cross2(p, q, x);
    const int s = c < 0 ? 0 : 1;
    if (best < 0 || d2 < best) {
      best = d2;
      side = s;
      ambiguous = false;
    } else if (d2 == best && s != side) {
      ambiguous = true;
    }
    on = on || on_segment(p, q, x);
  }
  return {side, on, ambiguous};
}

/// A closed mesh's triangles, exactly (the interface's own data: its vertices as read from the file).
using Mesh = std::vector<std::array<QPoint<3>, 3>>;

Mesh mesh_of(const geometry::Interface<3>& interface) {
  Mesh m;
  for (const auto& tri : interface.triangles()) {
    auto& t = m.emplace_back();
    for (std::size_t k = 0; k < 3; ++k) t[k] = {rational(tri[k][0]), rational(tri[k][1]), rational(tri[k][2])};
  }
  return m;
}

QPoint<3> sub(const QPoint<3>& a, const QPoint<3>& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
QPoint<3> cross(const QPoint<3>& a, const QPoint<3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Q dot(const QPoint<3>& a, const QPoint<3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// Whether x lies in the closed triangle (coplanar and within its edges).
bool on_triangle(const QPoint<3>& a, const QPoint<3>& b, const QPoint<3>& c, const QPoint<3>& x) {
  const auto n = cross(sub(b, a), sub(c, a));
  if (dot(n, sub(x, a)) != 0) return false;
  const Q s0 = dot(n, cross(sub(b, a), sub(x, a))), s1 = dot(n, cross(sub(c, b), sub(x, b))), s2 = dot(n, cross(sub(a, c), sub(x, c)));
  return s0 >= 0 && s1 >= 0 && s2 >= 0;
}

Verdict mesh_side(const Mesh& m, const QPoint<3>& x) {
  for (const auto& t : m)
    if (on_triangle(t[0], t[1], t[2], x)) return {1, true, false};
  // Rays x + t d, t > 0, in directions with no simple relation to lattices, until one crosses
  // every triangle it meets in its interior.
  for (int k = 1; k < 64; ++k) {
    const QPoint<3> d{Q(1), Q(Z(7 * k + 3), Z(97)), Q(Z(13 * k + 5), Z(89))};
    bool degenerate = false, inside = false;
    for (const auto& tri : m) {
      const auto& a = tri[0];
      const auto e1 = sub(tri[1], a), e2 = sub(tri[2], a), s = sub(x, a);
      const auto p = cross(d, e2);
      const Q det = dot(e1, p);
      if (det == 0) {  // the ray parallel to the triangle's plane: degenerate when in it
        if (dot(cross(e1, e2), s) == 0) degenerate = true;
        continue;
      }
      const Q u = dot(s, p) / det;
      const auto qv = cross(s, e1);
      const Q w = dot(d, qv) / det, t = dot(e2, qv) / det;
      if (t <= 0 || u < 0 || w < 0 || u + w > 1) continue;
      if (u == 0 || w == 0 || u + w == 1) {
        degenerate = true;
        break;
      }
      inside = !inside;
    }
    if (!degenerate) return {inside ? 1 : 0, false, false};
  }
  throw InputError("sides check: no ray from the point avoids the mesh's edges");
}

}  // namespace

template <int Dim>
CheckResult sides_check(const CaseSpec& spec, const geometry::Interface<Dim>* interface, const ParticleSet<Dim, Real>& particles,
                        long ties) {
  if (!spec.interface || !interface) throw InputError("case '" + spec.name + "': the sides check needs a case with an interface");
  const InterfaceSpec& f = *spec.interface;
  std::vector<QPoint<2>> polyline;
  Mesh mesh;
  if constexpr (Dim == 2) {
    if (f.type == "polygon" && !f.file.empty())
      for (const auto& p : geometry::read_vertices_csv(f.file)) polyline.push_back({rational(p[0]), rational(p[1])});
    for (const auto& p : f.points) polyline.push_back(rational_point<2>(p));
  }
  if constexpr (Dim == 3) {
    if (f.type == "mesh") mesh = mesh_of(*interface);
  }
  const auto verdict = [&](const Vec<Dim, Real>& xr) -> Verdict {
    QPoint<Dim> x;
    for (int a = 0; a < Dim; ++a) x[static_cast<std::size_t>(a)] = rational(xr[a]);
    if (f.type == "halfspace" || f.type == "sphere") {
      Q lhs = 0;
      for (int a = 0; a < Dim; ++a) {
        const auto k = static_cast<std::size_t>(a);
        if (f.type == "halfspace") lhs += rational(f.normal[k]) * x[k];
        else lhs += (x[k] - rational(f.center[k])) * (x[k] - rational(f.center[k]));
      }
      const Q rhs = f.type == "halfspace" ? rational(f.offset) : rational(f.radius) * rational(f.radius);
      const bool in = f.type == "halfspace" ? lhs >= rhs : lhs <= rhs;
      return {in ? 1 : 0, lhs == rhs, false};
    }
    if constexpr (Dim == 2) {
      if (f.type == "polygon") return polygon_side(polyline, x);
      if (f.type == "crack") return crack_side(polyline, x);
    }
    if constexpr (Dim == 3) {
      if (f.type == "mesh") return mesh_side(mesh, x);
    }
    throw InputError("sides check: no predicate for a " + std::to_string(Dim) + "D " + f.type + " interface");
  };
  CheckResult r;
  r.id = "sides/" + spec.name;
  r.type = "sides";
  r.case_name = spec.name;
  r.dimension = Dim;
  r.n_particles = particles.size();
  std::size_t on = 0, ambiguous = 0, wrong = 0;
  std::string example;
  for (std::size_t j = 0; j < particles.size(); ++j) {
    const auto v = verdict(particles.positions[j]);
    on += v.on;
    ambiguous += v.ambiguous;
    if (!v.ambiguous && v.side != particles.sides[j] && wrong++ == 0) {
      std::string at;
      for (int a = 0; a < Dim; ++a) at += (a ? ", " : "") + format_roundtrip(particles.positions[j][a]);
      example = fmt::format("particle {} at ({}){} has side {}, the predicate gives {}", j, at, v.on ? ", on the interface," : "",
                            particles.sides[j], v.side);
    }
  }
  const std::string counts = fmt::format("{} particles, {} on the interface{}", particles.size(), on,
                                         ambiguous ? fmt::format(", {} equally near two crack segments", ambiguous) : "");
  if (wrong) {
    r.status = CheckStatus::fail;
    r.message = fmt::format("{} {}: {} of {} sides differ from the exact predicate: {}", spec.name, f.type, wrong, particles.size(), example);
  } else if (static_cast<long>(on) < ties) {
    r.status = CheckStatus::fail;
    r.message = fmt::format("{} {}: {} particles on the interface, the check asks for at least {}", spec.name, f.type, on, ties);
  } else {
    r.message = fmt::format("{}: every side as the exact predicate gives it", counts);
  }
  return r;
}

template CheckResult sides_check<1>(const CaseSpec&, const geometry::Interface<1>*, const ParticleSet<1, Real>&, long);
template CheckResult sides_check<2>(const CaseSpec&, const geometry::Interface<2>*, const ParticleSet<2, Real>&, long);
template CheckResult sides_check<3>(const CaseSpec&, const geometry::Interface<3>*, const ParticleSet<3, Real>&, long);

}  // namespace mfv::verify
