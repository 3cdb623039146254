// Interfaces: exact side classification (points placed exactly on edges, vertices, faces, the
// crack line and tip), visibility through a crack, chords inside regions, file validation.
#define BOOST_TEST_MODULE geometry
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/generators.hpp"

#include <filesystem>

namespace {
using mfv::Real;
using mfv::geometry::Interface;
using V2 = mfv::Vec<2, Real>;
using V3 = mfv::Vec<3, Real>;
namespace fs = std::filesystem;

Real below(Real x) { return std::nextafter(x, -std::numeric_limits<Real>::infinity()); }
Real above(Real x) { return std::nextafter(x, std::numeric_limits<Real>::infinity()); }

template <typename F>
void expect_input_error(F&& f, const std::string& what) {
  try {
    f();
  } catch (const mfv::InputError& e) {
    BOOST_TEST_CONTEXT(e.what()) BOOST_TEST(std::string(e.what()).find(what) != std::string::npos);
    return;
  }
  BOOST_ERROR("no error, expected: " << what);
}

std::string temp(const std::string& name, const std::string& content) {
  const auto p = (fs::temp_directory_path() / ("mfv_geom_" + std::to_string(::getpid()) + "_" + name)).string();
  mfv::write_file_atomically(p, content);
  return p;
}

const std::string kCubeOff =
    "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
}  // namespace

// Closed regions: on the boundary is side 1, one ulp outside is side 0, in long double exactly.
BOOST_AUTO_TEST_CASE(halfspace_and_sphere_boundaries) {
  const auto plane = mfv::geometry::make_halfspace<2>(V2(1, 0), 0.1L);
  BOOST_TEST(plane->side(V2(0.1L, 7)) == 1);
  BOOST_TEST(plane->side(V2(below(0.1L), 7)) == 0);
  BOOST_TEST(plane->side(V2(static_cast<double>(0.1L), 7)) == (static_cast<double>(0.1L) >= 0.1L ? 1 : 0));
  const auto tilted = mfv::geometry::make_halfspace<3>(V3(3, 4, 0), 5);
  BOOST_TEST(tilted->side(V3(1, 0.5L, -9)) == 1);  // 3 + 2 = 5: on the plane
  BOOST_TEST(tilted->side(V3(1, below(0.5L), -9)) == 0);
  const auto disk = mfv::geometry::make_sphere<2>(V2(0, 0), 5);
  BOOST_TEST(disk->side(V2(3, 4)) == 1);  // exactly on the circle
  BOOST_TEST(disk->side(V2(3, above(4))) == 0);
  const auto interval = mfv::geometry::make_sphere<1>(mfv::Vec<1, Real>(2), 0.5L);
  BOOST_TEST(interval->side(mfv::Vec<1, Real>(2.5L)) == 1);
  BOOST_TEST(interval->side(mfv::Vec<1, Real>(above(2.5L))) == 0);
  const auto ball = mfv::geometry::make_sphere<3>(V3(0, 0, 0), 3);
  BOOST_TEST(ball->side(V3(1, 2, 2)) == 1);
  BOOST_TEST(ball->side(V3(1, 2, above(2))) == 0);
  expect_input_error([] { mfv::geometry::make_halfspace<2>(V2(0, 0), 1); }, "the normal must be finite and non-zero");
  expect_input_error([] { mfv::geometry::make_sphere<2>(V2(0, 0), -1); }, "the radius positive");
}

// Polygons: vertices and edge points (including the reflex corner of an L) are inside; one ulp
// out is outside; clockwise or counter-clockwise alike; defects named.
BOOST_AUTO_TEST_CASE(polygon) {
  const std::vector<V2> l_shape{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // reflex corner (1, 1)
  for (const bool clockwise : {false, true}) {
    auto v = l_shape;
    if (clockwise) std::reverse(v.begin(), v.end());
    const auto p = mfv::geometry::make_polygon(v, "L");
    for (const auto& x : l_shape) BOOST_TEST(p->side(x) == 1);
    BOOST_TEST(p->side(V2(1.5L, 1)) == 1);               // on the top edge of the foot
    BOOST_TEST(p->side(V2(1.5L, above(1))) == 0);         // one ulp above it
    BOOST_TEST(p->side(V2(above(1), above(1))) == 0);     // just beyond the reflex corner
    BOOST_TEST(p->side(V2(below(1), below(1))) == 1);
    BOOST_TEST(p->side(V2(0.5L, 0.5L)) == 1);
    BOOST_TEST(p->side(V2(3, 3)) == 0);
  }
  expect_input_error([] { mfv::geometry::make_polygon({{0, 0}, {1, 0}}, "p.toml"); }, "p.toml: polygon: needs at least 3 vertices, got 2");
  expect_input_error([] { mfv::geometry::make_polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}, "p.toml"); },
                     "p.toml: polygon: vertices 2 and 3 coincide at (1, 0) (a degenerate edge)");
  expect_input_error([] { mfv::geometry::make_polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, "bowtie.toml"); },
                     "bowtie.toml: polygon: self-intersecting boundary (edge 1 from (0, 0) meets edge 3 from (1, 0))");
  // Chords: the square [0,1]^2 along y = 0.5 from x = -1 to x = 2: inside for t in [1/3, 2/3].
  const auto sq = mfv::geometry::make_polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, "square");
  const auto chord = sq->inside_intervals(V2(-1, 0.5L), V2(2, 0.5L));
  BOOST_TEST(chord.size() == 1u);
  BOOST_TEST(std::fabs(chord[0].first - 1.0L / 3) < 1e-18L);
  BOOST_TEST(std::fabs(chord[0].second - 2.0L / 3) < 1e-18L);
  // Along the L's boundary-touching line y = 1: the foot's top edge and the leg are inside.
  const auto along = mfv::geometry::make_polygon(l_shape, "L")->inside_intervals(V2(-1, 1), V2(3, 1));
  BOOST_TEST(along.size() == 1u);
  BOOST_TEST(along[0].first == 0.25L);
  BOOST_TEST(along[0].second == 0.75L);
  // Coordinates beyond double's range and below its normal range are still exact (long double
  // has both): a triangle with legs 1e777 (overflowed to inf and killed mfverify with SIGFPE,
  // found by fuzz_polygon_csv) and one with legs 1e-4000 (lost to underflow before).
  for (const Real s : {1e777L, 1e-4000L}) {
    BOOST_TEST_CONTEXT("scale " << s) {
      const auto tri = mfv::geometry::make_polygon({{0, 0}, {s, 0}, {0, s}}, "tri");
      BOOST_TEST(tri->side(V2(s / 4, s / 4)) == 1);
      BOOST_TEST(tri->side(V2(s, s)) == 0);
      // Just inside and just outside the hypotenuse x + y = s, one ulp apart.
      const Real x = s / 2, y_in = std::nextafter(s / 2, Real(0)), y_out = std::nextafter(s / 2, s);
      BOOST_TEST(tri->side(V2(x, y_in)) == 1);
      BOOST_TEST(tri->side(V2(x, y_out)) == 0);
    }
  }
}

// Cracks: opposite faces do not see each other; beyond the tip they do; a particle on the crack
// line sees both faces; crossing exactly through an interior vertex is blocked, touching it is
// not.
BOOST_AUTO_TEST_CASE(crack_visibility) {
  const auto c = mfv::geometry::make_crack({{0, 0}, {1, 0}}, "crack");
  BOOST_TEST(c->visibility);
  BOOST_TEST(c->blocks(V2(0.5L, 0.1L), V2(0.5L, -0.1L)));
  BOOST_TEST(c->blocks(V2(0.2L, 0.3L), V2(0.9L, -0.05L)));
  BOOST_TEST(!c->blocks(V2(1.5L, 0.1L), V2(1.5L, -0.1L)));    // beyond the tip
  BOOST_TEST(!c->blocks(V2(1, 0.1L), V2(1, -0.1L)));          // exactly through the tip
  BOOST_TEST(!c->blocks(V2(0.5L, 0), V2(0.5L, 0.1L)));        // from a particle on the crack
  BOOST_TEST(!c->blocks(V2(0.5L, 0), V2(0.5L, -0.1L)));
  BOOST_TEST(!c->blocks(V2(0.2L, 0.1L), V2(0.8L, 0.1L)));     // same face
  BOOST_TEST(c->side(V2(0.5L, 0.1L)) == 1);
  BOOST_TEST(c->side(V2(0.5L, -0.1L)) == 0);
  BOOST_TEST(c->side(V2(0.5L, 0)) == 1);                       // on the crack: side 1
  BOOST_TEST(c->side(V2(3, -1e-30L)) == 0);                    // the faces extend beyond the tip
  BOOST_TEST(c->inside_intervals(V2(0, 0), V2(1, 1)).empty());
  // A V-shaped crack (0,1)-(1,0)-(2,1): vertical segments through the interior vertex (1, 0).
  const auto v = mfv::geometry::make_crack({{0, 1}, {1, 0}, {2, 1}}, "vee");
  BOOST_TEST(v->blocks(V2(1, 0.5L), V2(1, -0.5L)));           // crosses through the vertex
  BOOST_TEST(!v->blocks(V2(0.5L, -0.5L), V2(1.5L, -0.5L)));   // below the vertex
  BOOST_TEST(!v->blocks(V2(0, 0), V2(2, 0)));                 // touches the vertex from below: no crossing
  expect_input_error([] { mfv::geometry::make_crack({{0, 0}, {0, 0}, {1, 0}}, "c.toml"); },
                     "c.toml: crack: points 1 and 2 coincide at (0, 0) (a degenerate segment)");
  expect_input_error([] { mfv::geometry::make_crack({{0, 0}}, "c.toml"); }, "needs at least 2 points");
}

// Neighbour lists with a crack: pairs across the faces disappear, pairs around the tip stay, the
// lists stay symmetric, every particle keeps itself.
BOOST_AUTO_TEST_CASE(visibility_filter) {
  auto set = mfv::lattice<2, Real>({20, 20}, 0.1L, V2(-0.95L, -0.95L));
  const auto crack = mfv::geometry::make_crack({{-1, 0}, {0.3L, 0}}, "crack");
  const auto nb = mfv::find_neighbors<2, Real>(set.positions, 0.3L);
  std::vector<int> removed;
  const auto vis = mfv::geometry::filter_by_visibility<2, Real>(nb, set.positions, *crack, &removed);
  const auto has = [&](const mfv::NeighborLists& l, std::size_t i, std::size_t j) {
    const auto r = l.of(i);
    return std::find(r.begin(), r.end(), static_cast<mfv::Index>(j)) != r.end();
  };
  std::size_t across = 0, beyond = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    BOOST_TEST(has(vis, i, i));
    for (const auto j : nb.of(i)) {
      BOOST_TEST(has(vis, i, j) == has(vis, j, i));
      const auto &a = set.positions[i], &b = set.positions[static_cast<std::size_t>(j)];
      const bool opposite = (a[1] > 0) != (b[1] > 0);
      if (opposite && a[0] < 0.2L && b[0] < 0.2L) {
        BOOST_TEST(!has(vis, i, j));
        ++across;
      }
      if (opposite && a[0] > 0.35L && b[0] > 0.35L) {
        BOOST_TEST(has(vis, i, j));
        ++beyond;
      }
    }
  }
  BOOST_TEST(across > 100u);
  BOOST_TEST(beyond > 10u);
  std::size_t total_removed = 0;
  for (const int r : removed) total_removed += static_cast<std::size_t>(r);
  BOOST_TEST(total_removed == nb.indices.size() - vis.indices.size());
}

BOOST_AUTO_TEST_CASE(mesh_classification_and_validation) {
  const auto cube = mfv::geometry::load_mesh(temp("cube.off", kCubeOff));
  BOOST_TEST(cube->side(V3(0.5L, 0.5L, 0.5L)) == 1);
  BOOST_TEST(cube->side(V3(1, 0.5L, 0.25L)) == 1);       // on a face
  BOOST_TEST(cube->side(V3(1, 1, 0.3L)) == 1);           // on an edge
  BOOST_TEST(cube->side(V3(1, 1, 1)) == 1);              // on a vertex
  BOOST_TEST(cube->side(V3(above(1), 0.5L, 0.5L)) == 0);
  BOOST_TEST(cube->side(V3(-2, 0.5L, 0.5L)) == 0);
  BOOST_TEST(cube->points_on(0.1L, V3::Zero(), V3::Ones()).size() == 8u);
  const auto chord = cube->inside_intervals(V3(-1, 0.5L, 0.5L), V3(3, 0.5L, 0.5L));
  BOOST_TEST(chord.size() == 1u);
  BOOST_TEST(chord[0].first == 0.25L);
  BOOST_TEST(chord[0].second == 0.5L);
  // The same cube as ASCII STL (corners repeated per facet).
  std::string stl = "solid cube\n";
  const int faces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                            {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (const auto& f : faces) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (const int v : f) stl += "vertex " + std::to_string(corner[v][0]) + " " + std::to_string(corner[v][1]) + " " + std::to_string(corner[v][2]) + "\n";
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid cube\n";
  const auto cube_stl = mfv::geometry::load_mesh(temp("cube.stl", stl));
  BOOST_TEST(cube_stl->side(V3(1, 1, 1)) == 1);
  BOOST_TEST(cube_stl->side(V3(0.5L, 0.5L, above(1))) == 0);
  // Defects.
  std::string open = kCubeOff;
  open.replace(open.find("8 12 0"), 6, "8 11 0");
  open.erase(open.rfind("3 3 4 7\n"));
  expect_input_error([&] { mfv::geometry::load_mesh(temp("open.off", open)); }, "open.off: mesh: not closed: the edge from");
  std::string flipped = kCubeOff;
  flipped.replace(flipped.find("3 0 2 1"), 7, "3 0 1 2");
  expect_input_error([&] { mfv::geometry::load_mesh(temp("flipped.off", flipped)); }, "flipped.off: mesh: not consistently oriented");
  expect_input_error([&] { mfv::geometry::load_mesh(temp("junk.off", "this is not a mesh\n")); }, "junk.off:1: mesh: expected 'OFF' as the first word, got 'this'");
  expect_input_error([&] { mfv::geometry::load_mesh(temp("mesh.obj", kCubeOff)); }, "expected an OFF (.off) or STL (.stl) file");
  expect_input_error([&] { mfv::geometry::load_mesh("/nonexistent/m.off"); }, "/nonexistent/m.off: mesh: cannot read");
  std::string degenerate = "OFF\n4 4 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 2\n3 0 2 3\n3 0 3 1\n3 1 3 2\n";
  expect_input_error([&] { mfv::geometry::load_mesh(temp("flat.off", degenerate)); }, "face 1 is a degenerate triangle");
  // A mesh below double's normal range (long double has it): the unit cube scaled by 1e-4000
  // classifies, cuts lines and gives its vertices back exactly (they were flushed to zero on their
  // way back to long double before). Beyond double's range a mesh is refused: CGAL's bounding
  // boxes are doubles (fuzz_mesh found a vertex 7.7E790 killing mfverify with SIGFPE).
  const auto scaled = [&](const char* scale) {
    std::string off;
    for (std::size_t k = 0, line = 0; k < kCubeOff.size(); ++k) {
      const char c = kCubeOff[k];
      if (c == '\n') ++line;
      off += (line >= 2 && line <= 9 && c == '1') ? std::string(scale) : std::string(1, c);  // the vertex lines
    }
    return off;
  };
  const Real s = 1e-4000L;
  const auto tiny = mfv::geometry::load_mesh(temp("tiny.off", scaled("1e-4000")));
  BOOST_TEST(tiny->side(V3(s / 2, s / 2, s / 2)) == 1);
  BOOST_TEST(tiny->side(V3(s, s / 2, s / 4)) == 1);  // on a face
  BOOST_TEST(tiny->side(V3(above(s), s / 2, s / 2)) == 0);
  const auto c = tiny->inside_intervals(V3(-s, s / 2, s / 2), V3(3 * s, s / 2, s / 2));
  BOOST_TEST(c.size() == 1u);
  if (c.size() == 1u) {
    BOOST_TEST(c[0].first == 0.25L);
    BOOST_TEST(c[0].second == 0.5L);
  }
  const auto corners = tiny->points_on(s, V3::Zero(), V3::Ones());
  BOOST_TEST(corners.size() == 8u);
  if (corners.size() == 8u) BOOST_TEST((corners[6] == V3(s, s, s)));
  expect_input_error([&] { mfv::geometry::load_mesh(temp("huge.off", scaled("1e777"))); },
                     "huge.off:4: mesh: vertex 1 (0-based): coordinate '1e777' is beyond double's range (|x| <= 1.7976931348623157e+308), which CGAL's bounding boxes need");
}

// The support domain cut by a region along a line: the disk's chord intersected with the
// region's intervals.
BOOST_AUTO_TEST_CASE(support_region_intervals) {
  const auto half = mfv::geometry::make_halfspace<2>(V2(1, 0), 0);
  // Line y = 0 from x = -2 to 2 (t = (x + 2) / 4), support disk |x - (0.5, 0)| < 1: x in
  // (-0.5, 1.5); region x >= 0: x in [0, 1.5) -> t in [0.5, 0.875].
  const auto iv = mfv::geometry::support_region_intervals<2>(*half, V2(0.5L, 0), 1, V2(-2, 0), V2(2, 0));
  BOOST_TEST(iv.size() == 1u);
  BOOST_TEST(std::fabs(iv[0].first - 0.5L) < 1e-18L);
  BOOST_TEST(std::fabs(iv[0].second - 0.875L) < 1e-18L);
  const auto ball = mfv::geometry::make_sphere<3>(V3::Zero(), 1);
  const auto ray = mfv::geometry::support_region_intervals<3>(*ball, V3(0.5L, 0, 0), 1, V3(-2, 0, 0), V3(2, 0, 0));
  BOOST_TEST(ray.size() == 1u);  // x in (-0.5, 1] -> t in (0.375, 0.75]
  BOOST_TEST(std::fabs(ray[0].first - 0.375L) < 1e-18L);
  BOOST_TEST(std::fabs(ray[0].second - 0.75L) < 1e-18L);
}

// Classification is exact, so it is identical on every run (and the same for double input).
BOOST_AUTO_TEST_CASE(deterministic_classification) {
  auto set = mfv::lattice<2, Real>({30, 30}, 0.1L, V2(-1.5L, -1.5L));
  mfv::perturb(set, 0.03L, 5);
  const auto disk = mfv::geometry::make_sphere<2>(V2(0.05L, -0.02L), 0.9L);
  const auto a = mfv::geometry::classify_sides<2, Real>(set.positions, *disk);
  const auto b = mfv::geometry::classify_sides<2, Real>(set.positions, *disk);
  BOOST_TEST(a == b, boost::test_tools::per_element());
  const auto n_inside = std::count(a.begin(), a.end(), 1);
  BOOST_TEST(n_inside > 200);
  BOOST_TEST(n_inside < 300);
}
