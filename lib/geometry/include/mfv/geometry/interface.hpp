// Interfaces between materials or regions, and what the schemes need from them: the side of a
// point, whether a segment crosses the interface (visibility), and where a segment lies inside a
// region (for quadrature). CGAL does the geometry behind this header, in its own translation
// units, with exact rational arithmetic: coordinates are converted exactly from long double, so
// a particle placed exactly on an edge or a vertex is classified exactly, identically everywhere.
//
// Policy for points on the interface (the seed's eq. 33 puts x = 0 on the x >= 0 side):
// regions are closed. A point inside a region or on its boundary has side 1, a point outside has
// side 0. For a crack (an open polyline, no region) the side of a point is its side of the
// segment nearest to it (left: 1, right: 0, on the line: 1), which extends the crack's two faces
// beyond its tips; the crack's own role is visibility: a segment that crosses it is blocked.
#pragma once

#include "mfv/core/types.hpp"

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace mfv::geometry {

template <int Dim>
class Interface {
 public:
  virtual ~Interface() = default;
  /// "halfspace", "sphere", "polygon", "crack", "mesh".
  virtual std::string type() const = 0;
  /// One line describing the shape (for reports).
  virtual std::string describe() const = 0;
  /// Side of a point: 1 in the closed region, 0 outside (crack: see above).
  virtual int side(const Vec<Dim, Real>& x) const = 0;
  /// Whether the closed segment a-b meets the interface in a way that blocks visibility: for a
  /// crack, any common point with the crack except when a or b lies on it and the segment does
  /// not cross to the other face; for regions, whether a and b are on different sides. A segment
  /// that only touches the crack's tip from beyond is not blocked.
  virtual bool blocks(const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) const = 0;
  /// Whether blocked neighbours are removed from the neighbour lists (default: cracks only).
  bool visibility = false;
  /// The parameter intervals [t0, t1] within [0, 1] where a + t (b - a) lies in the closed
  /// region, sorted and disjoint (crack: none). Computed in long double from exact
  /// intersections; used by the quadrature of support-domain-and-region integrals.
  virtual std::vector<std::pair<Real, Real>> inside_intervals(const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) const = 0;
  /// Points on the interface for generators: polygon and crack vertices (the crack tips
  /// included) and points along the edges at about `spacing`; points on a sphere or a plane
  /// patch within [lo, hi]; mesh vertices.
  virtual std::vector<Vec<Dim, Real>> points_on(Real spacing, const Vec<Dim, Real>& lo, const Vec<Dim, Real>& hi) const = 0;
  /// 2D, for quadrature breakpoints: the points where the interface's boundary meets the circle
  /// |y - c| = r, and (curved boundaries) the points where a ray from c is tangent to it.
  /// Default: none (the adaptive rule then finds the kinks itself).
  virtual std::vector<Vec<Dim, Real>> circle_crossings(const Vec<Dim, Real>&, Real) const { return {}; }
  /// The triangles of a closed mesh (its vertices as read from the file, each face oriented as
  /// there), for checks that classify points by a predicate of their own; empty otherwise.
  virtual std::vector<std::array<Vec<Dim, Real>, 3>> triangles() const { return {}; }
};

/// n . x >= offset (side 1). Throws InputError for a zero or non-finite normal.
template <int Dim>
std::unique_ptr<Interface<Dim>> make_halfspace(const Vec<Dim, Real>& normal, Real offset);

/// |x - centre| <= radius (an interval in 1D, a disk in 2D, a ball in 3D).
template <int Dim>
std::unique_ptr<Interface<Dim>> make_sphere(const Vec<Dim, Real>& centre, Real radius);

/// A simple polygon (either orientation). Throws InputError (naming `source`) for fewer than 3
/// vertices, repeated consecutive vertices (a degenerate edge), or a self-intersecting boundary.
std::unique_ptr<Interface<2>> make_polygon(const std::vector<Vec<2, Real>>& vertices, const std::string& source);

/// An open polyline crack. Throws InputError for fewer than 2 points or a degenerate segment.
std::unique_ptr<Interface<2>> make_crack(const std::vector<Vec<2, Real>>& points, const std::string& source);

/// A closed, consistently oriented triangle mesh read from an OFF or STL file. Throws InputError
/// naming the file and the defect: unreadable, not triangles, a boundary edge (not closed), an
/// edge used twice in the same direction (not consistently oriented), a degenerate triangle.
std::unique_ptr<Interface<3>> load_mesh(const std::string& path);

/// Reads polygon vertices from a CSV file with a header "x,y" (docs/formats.md).
std::vector<Vec<2, Real>> read_vertices_csv(const std::string& path);

}  // namespace mfv::geometry
