// Simple polygons and open polyline cracks (2D), with CGAL's exact rational kernel.
#include "exact.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <CGAL/Polygon_2.h>
#include <CGAL/intersections.h>

namespace mfv::geometry {

namespace {

using detail::EK;
using detail::exact;
using detail::point;
using detail::Q;
using P2 = EK::Point_2;
using S2 = EK::Segment_2;

/// Parameter of a point on the line a + t (b - a).
Q parameter(const P2& p, const P2& a, const P2& b) {
  const auto d = b - a;
  return ((p - a) * d) / d.squared_length();
}

/// The parameters where segment ab meets segment e (a point, or both ends of an overlap).
void add_breaks(const S2& ab, const S2& e, std::vector<Q>& breaks) {
  if (!CGAL::do_intersect(ab, e)) return;
  const auto hit = CGAL::intersection(ab, e);
  if (!hit) return;
  if (const P2* p = boost::get<P2>(&*hit)) breaks.push_back(parameter(*p, ab.source(), ab.target()));
  else if (const S2* s = boost::get<S2>(&*hit)) {
    breaks.push_back(parameter(s->source(), ab.source(), ab.target()));
    breaks.push_back(parameter(s->target(), ab.source(), ab.target()));
  }
}

std::vector<Vec<2, Real>> along(const std::vector<Vec<2, Real>>& v, bool closed, Real spacing) {
  std::vector<Vec<2, Real>> out;
  const std::size_t n = v.size(), edges = closed ? n : n - 1;
  for (std::size_t e = 0; e < edges; ++e) {
    const auto& p = v[e];
    const auto& q = v[(e + 1) % n];
    out.push_back(p);
    const int steps = std::max(1, static_cast<int>(std::ceil((q - p).norm() / spacing)));
    for (int k = 1; k < steps; ++k) out.push_back(p + (q - p) * (Real(k) / steps));
  }
  if (!closed) out.push_back(v.back());
  return out;
}

std::string vertex_text(const Vec<2, Real>& x) { return "(" + format_roundtrip(x[0]) + ", " + format_roundtrip(x[1]) + ")"; }

class Polygon final : public Interface<2> {
 public:
  Polygon(std::vector<Vec<2, Real>> v, const std::string& source) : v_(std::move(v)) {
    if (v_.size() < 3) throw InputError(source + ": polygon: needs at least 3 vertices, got " + std::to_string(v_.size()));
    for (const auto& x : v_) poly_.push_back(point(x));
    const std::size_t n = v_.size();
    for (std::size_t e = 0; e < n; ++e)
      if (poly_[e] == poly_[(e + 1) % n])
        throw InputError(source + ": polygon: vertices " + std::to_string(e + 1) + " and " + std::to_string((e + 1) % n + 1) +
                         " coincide at " + vertex_text(v_[e]) + " (a degenerate edge)");
    if (!poly_.is_simple()) {
      // Name two edges that meet although they are not neighbours (or overlap if they are).
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
          const S2 ei(poly_[i], poly_[(i + 1) % n]), ej(poly_[j], poly_[(j + 1) % n]);
          const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
          if (!CGAL::do_intersect(ei, ej)) continue;
          const auto hit = CGAL::intersection(ei, ej);
          if (adjacent && hit && boost::get<P2>(&*hit)) continue;  // the shared vertex only
          throw InputError(source + ": polygon: self-intersecting boundary (edge " + std::to_string(i + 1) + " from " +
                           vertex_text(v_[i]) + " meets edge " + std::to_string(j + 1) + " from " + vertex_text(v_[j]) + ")");
        }
      throw InputError(source + ": polygon: the boundary is not simple");
    }
  }
  std::string type() const override { return "polygon"; }
  std::string describe() const override { return "polygon with " + std::to_string(v_.size()) + " vertices"; }
  int side(const Vec<2, Real>& x) const override { return poly_.bounded_side(point(x)) != CGAL::ON_UNBOUNDED_SIDE ? 1 : 0; }
  bool blocks(const Vec<2, Real>& a, const Vec<2, Real>& b) const override {
    // For regions the sides decide; with visibility enabled, any crossing of the boundary
    // between the endpoints blocks too (a thin wall).
    if (side(a) != side(b)) return true;
    const P2 pa = point(a), pb = point(b);
    if (pa == pb) return false;
    const S2 ab(pa, pb);
    for (auto e = poly_.edges_begin(); e != poly_.edges_end(); ++e) {
      if (!CGAL::do_intersect(ab, *e)) continue;
      const auto hit = CGAL::intersection(ab, *e);
      if (const P2* p = hit ? boost::get<P2>(&*hit) : nullptr; p && (*p == pa || *p == pb)) continue;
      return true;
    }
    return false;
  }
  std::vector<std::pair<Real, Real>> inside_intervals(const Vec<2, Real>& a, const Vec<2, Real>& b) const override {
    const P2 pa = point(a), pb = point(b);
    if (pa == pb) return side(a) ? std::vector<std::pair<Real, Real>>{{0, 1}} : std::vector<std::pair<Real, Real>>{};
    const S2 ab(pa, pb);
    std::vector<Q> breaks;
    for (auto e = poly_.edges_begin(); e != poly_.edges_end(); ++e) add_breaks(ab, *e, breaks);
    return detail::intervals_from_breaks(breaks, [&](const Q& t) {
      return poly_.bounded_side(pa + t * (pb - pa)) != CGAL::ON_UNBOUNDED_SIDE;
    });
  }
  std::vector<Vec<2, Real>> points_on(Real spacing, const Vec<2, Real>&, const Vec<2, Real>&) const override {
    return along(v_, true, spacing);
  }
  std::vector<Vec<2, Real>> circle_crossings(const Vec<2, Real>& c, Real r) const override {
    std::vector<Vec<2, Real>> out(v_);  // the vertices: kinks of the angular integrand
    for (std::size_t e = 0; e < v_.size(); ++e) {
      const Vec<2, Real>& p = v_[e];
      const Vec<2, Real> d = v_[(e + 1) % v_.size()] - p, f = p - c;
      const Real a = d.squaredNorm(), b = 2 * f.dot(d), cc = f.squaredNorm() - r * r, disc = b * b - 4 * a * cc;
      if (disc < 0) continue;
      for (const Real sgn : {Real(1), Real(-1)}) {
        const Real t = (-b + sgn * std::sqrt(disc)) / (2 * a);
        if (t >= 0 && t <= 1) out.push_back(p + t * d);
      }
    }
    return out;
  }

 private:
  std::vector<Vec<2, Real>> v_;
  CGAL::Polygon_2<EK> poly_;
};

class Crack final : public Interface<2> {
 public:
  Crack(std::vector<Vec<2, Real>> p, const std::string& source) : v_(std::move(p)) {
    if (v_.size() < 2) throw InputError(source + ": crack: needs at least 2 points, got " + std::to_string(v_.size()));
    for (const auto& x : v_) pts_.push_back(point(x));
    for (std::size_t k = 0; k + 1 < pts_.size(); ++k) {
      if (pts_[k] == pts_[k + 1])
        throw InputError(source + ": crack: points " + std::to_string(k + 1) + " and " + std::to_string(k + 2) +
                         " coincide at " + vertex_text(v_[k]) + " (a degenerate segment)");
      segs_.emplace_back(pts_[k], pts_[k + 1]);
    }
    visibility = true;
  }
  std::string type() const override { return "crack"; }
  std::string describe() const override {
    return "crack polyline with " + std::to_string(v_.size()) + " points, tips " + vertex_text(v_.front()) + " and " + vertex_text(v_.back());
  }
  int side(const Vec<2, Real>& x) const override {
    const P2 p = point(x);
    std::size_t best = 0;
    Q best_d = CGAL::squared_distance(p, segs_[0]);
    for (std::size_t k = 1; k < segs_.size(); ++k) {
      const Q d = CGAL::squared_distance(p, segs_[k]);
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    return CGAL::orientation(segs_[best].source(), segs_[best].target(), p) == CGAL::RIGHT_TURN ? 0 : 1;
  }
  bool blocks(const Vec<2, Real>& a, const Vec<2, Real>& b) const override {
    const P2 pa = point(a), pb = point(b);
    if (pa == pb) return false;
    for (std::size_t k = 0; k < segs_.size(); ++k) {
      const auto& s = segs_[k];
      // A proper crossing: the segments' endpoints strictly on opposite sides of each other.
      const auto oa = CGAL::orientation(s.source(), s.target(), pa), ob = CGAL::orientation(s.source(), s.target(), pb);
      const auto os = CGAL::orientation(pa, pb, s.source()), ot = CGAL::orientation(pa, pb, s.target());
      if (oa * ob < 0 && os * ot < 0) return true;
      // Through an interior vertex of the polyline: blocked when a and b lie in different
      // wedges at that vertex.
      if (k == 0) continue;
      const P2& v = s.source();
      if (os != CGAL::COLLINEAR || v == pa || v == pb || !S2(pa, pb).has_on(v)) continue;
      if (wedge_side(k, pa) * wedge_side(k, pb) < 0) return true;
    }
    return false;
  }
  std::vector<std::pair<Real, Real>> inside_intervals(const Vec<2, Real>&, const Vec<2, Real>&) const override { return {}; }
  std::vector<Vec<2, Real>> points_on(Real spacing, const Vec<2, Real>&, const Vec<2, Real>&) const override {
    return along(v_, false, spacing);
  }

 private:
  /// +1 left, -1 right, 0 on the polyline, of a point near interior vertex k (between segments
  /// k-1 and k): the left region is the intersection of the two left half-planes at a left turn
  /// and their union at a right turn.
  int wedge_side(std::size_t k, const P2& y) const {
    const P2 &p = pts_[k - 1], &v = pts_[k], &q = pts_[k + 1];
    const int o1 = CGAL::orientation(p, v, y), o2 = CGAL::orientation(v, q, y);
    if (o1 == 0 || o2 == 0) return 0;
    const int turn = CGAL::orientation(p, v, q);
    const bool left = turn >= 0 ? (o1 > 0 && o2 > 0) : (o1 > 0 || o2 > 0);
    return left ? 1 : -1;
  }
  std::vector<Vec<2, Real>> v_;
  std::vector<P2> pts_;
  std::vector<S2> segs_;
};

}  // namespace

std::unique_ptr<Interface<2>> make_polygon(const std::vector<Vec<2, Real>>& vertices, const std::string& source) {
  for (const auto& x : vertices)
    if (!x.allFinite()) throw InputError(source + ": polygon: a vertex is not finite");
  return std::make_unique<Polygon>(vertices, source);
}

std::unique_ptr<Interface<2>> make_crack(const std::vector<Vec<2, Real>>& points, const std::string& source) {
  for (const auto& x : points)
    if (!x.allFinite()) throw InputError(source + ": crack: a point is not finite");
  return std::make_unique<Crack>(points, source);
}

}  // namespace mfv::geometry
