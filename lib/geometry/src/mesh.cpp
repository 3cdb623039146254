// Closed triangle meshes (3D) read from OFF or STL, with CGAL's exact rational kernel.
#include "exact.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>
#include <filesystem>
#include <sstream>
#include <map>

namespace mfv::geometry {

namespace {

using detail::EK;
using detail::point;
using detail::Q;
using P3 = EK::Point_3;
using Mesh = CGAL::Surface_mesh<P3>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<EK, Primitive>>;

class TriangleMesh final : public Interface<3> {
 public:
  TriangleMesh(const std::string& path, std::vector<P3> points, std::vector<std::vector<std::size_t>> faces)
      : path_(path), n_faces_(faces.size()) {
    for (const auto& p : points) vertices_.push_back(detail::vec(p));
    for (const auto& f : faces) triangles_.push_back({vertices_[f[0]], vertices_[f[1]], vertices_[f[2]]});
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, faces, mesh_);
    tree_ = std::make_unique<Tree>(mesh_.faces_begin(), mesh_.faces_end(), mesh_);
    inside_ = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, EK>>(*tree_);
  }
  std::string type() const override { return "mesh"; }
  std::string describe() const override {
    return "closed triangle mesh " + std::filesystem::path(path_).filename().string() + " (" + std::to_string(vertices_.size()) +
           " vertices, " + std::to_string(n_faces_) + " triangles)";
  }
  int side(const Vec<3, Real>& x) const override { return (*inside_)(point(x)) != CGAL::ON_UNBOUNDED_SIDE ? 1 : 0; }
  bool blocks(const Vec<3, Real>& a, const Vec<3, Real>& b) const override {
    if (side(a) != side(b)) return true;
    const P3 pa = point(a), pb = point(b);
    if (pa == pb) return false;
    // With visibility: any meeting of the open segment with the surface (a thin feature).
    std::vector<Tree::Intersection_and_primitive_id<EK::Segment_3>::Type> hits;
    tree_->all_intersections(EK::Segment_3(pa, pb), std::back_inserter(hits));
    for (const auto& h : hits) {
      if (const P3* p = boost::get<P3>(&h.first); p && (*p == pa || *p == pb)) continue;
      return true;
    }
    return false;
  }
  std::vector<std::pair<Real, Real>> inside_intervals(const Vec<3, Real>& a, const Vec<3, Real>& b) const override {
    const P3 pa = point(a), pb = point(b);
    if (pa == pb) return side(a) ? std::vector<std::pair<Real, Real>>{{0, 1}} : std::vector<std::pair<Real, Real>>{};
    const auto d = pb - pa;
    const Q len2 = d.squared_length();
    std::vector<Tree::Intersection_and_primitive_id<EK::Segment_3>::Type> hits;
    tree_->all_intersections(EK::Segment_3(pa, pb), std::back_inserter(hits));
    std::vector<Q> breaks;
    for (const auto& h : hits) {
      if (const P3* p = boost::get<P3>(&h.first)) breaks.push_back(((*p - pa) * d) / len2);
      else if (const EK::Segment_3* s = boost::get<EK::Segment_3>(&h.first)) {
        breaks.push_back(((s->source() - pa) * d) / len2);
        breaks.push_back(((s->target() - pa) * d) / len2);
      }
    }
    return detail::intervals_from_breaks(breaks, [&](const Q& t) { return (*inside_)(pa + t * d) != CGAL::ON_UNBOUNDED_SIDE; });
  }
  std::vector<Vec<3, Real>> points_on(Real, const Vec<3, Real>&, const Vec<3, Real>&) const override { return vertices_; }
  std::vector<std::array<Vec<3, Real>, 3>> triangles() const override { return triangles_; }

 private:
  std::string path_;
  std::size_t n_faces_;
  std::vector<Vec<3, Real>> vertices_;
  std::vector<std::array<Vec<3, Real>, 3>> triangles_;
  Mesh mesh_;
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, EK>> inside_;
};

std::string vertex_text(const P3& p) {
  const auto v = detail::vec(p);
  return "(" + format_roundtrip(v[0]) + ", " + format_roundtrip(v[1]) + ", " + format_roundtrip(v[2]) + ")";
}

/// A binary STL's precheck: its triangle count against its size, and every vertex coordinate
/// finite (CGAL converts the vertices exactly to GMP rationals, and GMP raises SIGFPE on NaN or
/// infinity: found by tests/fuzz/fuzz_mesh, where mfverify died by a signal). Throws InputError.
void precheck_binary_stl(const std::string& path, const std::string& text) {
  if (text.size() < 84)
    throw InputError(path + ": mesh: binary STL of " + std::to_string(text.size()) + " bytes, shorter than its 84-byte header");
  std::uint32_t n = 0;
  for (int b = 3; b >= 0; --b) n = (n << 8) | static_cast<unsigned char>(text[80 + static_cast<std::size_t>(b)]);
  const std::uint64_t need = 84 + 50 * static_cast<std::uint64_t>(n);
  if (need != text.size())
    throw InputError(path + ": mesh: binary STL header declares " + std::to_string(n) + " triangles (" + std::to_string(need) +
                     " bytes), the file has " + std::to_string(text.size()) + " bytes");
  // Each triangle: a normal and 3 vertices (12 little-endian floats), 2 attribute bytes.
  for (std::uint32_t t = 0; t < n; ++t)
    for (int c = 3; c < 12; ++c) {
      std::uint32_t bits = 0;
      const std::size_t at = 84 + 50 * static_cast<std::size_t>(t) + 4 * static_cast<std::size_t>(c);
      for (int b = 3; b >= 0; --b) bits = (bits << 8) | static_cast<unsigned char>(text[at + static_cast<std::size_t>(b)]);
      if ((bits & 0x7f800000u) == 0x7f800000u)  // exponent all ones: infinity or NaN
        throw InputError(path + ": mesh: binary STL triangle " + std::to_string(t) + " (0-based), vertex " + std::to_string(c / 3 - 1) +
                         " (0-based): a coordinate is " + ((bits & 0x007fffffu) ? "NaN" : "infinite") + " (vertices must be finite)");
    }
}

/// An OFF file as tokens: the non-comment, non-blank lines ('#' starts a comment), each with
/// its 1-based line number; where(k) prefixes a message with the file and line of tokens k.
struct OffLines {
  std::string path;
  std::vector<std::vector<std::string>> lines;
  std::vector<long> line_no;
  std::string where(std::size_t line) const {
    return path + ":" + std::to_string(line_no[std::min(line, lines.size() - 1)]) + ": mesh: ";
  }
};

OffLines off_tokens(const std::string& path, const std::string& text) {
  OffLines off{path, {}, {}};
  std::istringstream in(text);
  std::string l;
  long number = 0;
  while (std::getline(in, l)) {
    ++number;
    if (const auto hash = l.find('#'); hash != std::string::npos) l.erase(hash);
    std::istringstream ls(l);
    std::vector<std::string> tokens;
    for (std::string t; ls >> t;) tokens.push_back(t);
    if (tokens.empty()) continue;
    off.lines.push_back(std::move(tokens));
    off.line_no.push_back(number);
  }
  if (off.lines.empty()) throw InputError(path + ": mesh: empty file (expected an OFF header)");
  return off;
}

/// The OFF header: "OFF" as the first word (plain OFF only), then the counts "V F E" on the
/// same line or the next. Returns the index of the counts' line; counts[0..2] = V, F, E, with
/// V + F lines after it. Throws InputError.
std::size_t read_off_header(const OffLines& off, long (&counts)[3]) {
  const auto& lines = off.lines;
  std::size_t first = 0, pos = 0;
  // Only plain OFF: CGAL also reads COFF, NOFF, nOFF, ... and even "OFF" glued to other bytes,
  // with counts this check would not see (tests/fuzz/fuzz_mesh: "OFF\xfc 0 2000000000 0" made
  // CGAL reserve 4.8 GB for the faces).
  if (lines[0][0] != "OFF") {
    std::string shown;  // the word as printable ASCII, other bytes as \xHH
    for (const char c : lines[0][0].substr(0, 40)) {
      const auto u = static_cast<unsigned char>(c);
      if (u >= 0x20 && u < 0x7f) shown += c;
      else shown += "\\x" + std::string(1, "0123456789abcdef"[u >> 4]) + "0123456789abcdef"[u & 15];
    }
    throw InputError(off.path + ":" + std::to_string(off.line_no[0]) + ": mesh: expected 'OFF' as the first word, got '" + shown +
                     "' (COFF, NOFF and the other OFF variants are not supported)");
  }
  if (lines[0].size() == 1) first = 1;
  else pos = 1;
  if (first >= lines.size() || lines[first].size() < pos + 3)
    throw InputError(off.where(first) + "expected the counts 'vertices faces edges' after OFF");
  for (int k = 0; k < 3; ++k) {
    const auto v = parse_integer(lines[first][pos + static_cast<std::size_t>(k)]);
    if (!v || *v < 0)
      throw InputError(off.where(first) + "expected non-negative counts 'vertices faces edges' after OFF, got '" +
                       lines[first][pos + static_cast<std::size_t>(k)] + "'");
    counts[k] = *v;
  }
  const std::size_t rest = lines.size() - first - 1;
  if (static_cast<std::uint64_t>(counts[0]) + static_cast<std::uint64_t>(counts[1]) > rest)
    throw InputError(off.where(first) + "the header declares " + std::to_string(counts[0]) + " vertices and " + std::to_string(counts[1]) +
                     " faces, the file has " + std::to_string(rest) + " lines after it (truncated?)");
  return first;
}

/// The n_vertices vertex lines after the header line `first`: three finite decimals each,
/// within double's range; appended to points as exact points. Throws InputError.
void read_off_vertices(const OffLines& off, std::size_t first, long n_vertices, std::vector<P3>& points) {
  for (long v = 0; v < n_vertices; ++v) {
    const std::size_t li = first + 1 + static_cast<std::size_t>(v);
    const auto& line = off.lines[li];
    if (line.size() < 3)
      throw InputError(off.where(li) + "vertex " + std::to_string(v) + " has " + std::to_string(line.size()) + " coordinates, expected 3");
    Real x[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const auto c = parse_number<long double>(line[a]);
      if (!c)
        throw InputError(off.where(li) + "vertex " + std::to_string(v) + " (0-based): coordinate '" + line[a].substr(0, 40) +
                         "' is not a finite decimal number");
      // CGAL's bounding boxes (the AABB tree, Side_of_triangle_mesh) are doubles: a coordinate
      // beyond double's range would be an infinite bound, which GMP refuses with SIGFPE when the
      // exact query compares against it (found by tests/geometry at 1e777 after fuzz_mesh's
      // finding). Below double's range is fine: the boxes round outwards.
      if (std::fabs(*c) > static_cast<long double>(std::numeric_limits<double>::max()))
        throw InputError(off.where(li) + "vertex " + std::to_string(v) + " (0-based): coordinate '" + line[a].substr(0, 40) +
                         "' is beyond double's range (|x| <= " +
                         format_roundtrip(std::numeric_limits<double>::max()) + "), which CGAL's bounding boxes need");
      x[a] = *c;
    }
    points.emplace_back(detail::exact(x[0]), detail::exact(x[1]), detail::exact(x[2]));
  }
}

/// The counts[1] face lines after the vertices: "k i1 .. ik", k >= 1, every index a vertex
/// (0-based); appended to faces. Throws InputError.
void read_off_faces(const OffLines& off, std::size_t first, const long (&counts)[3], std::vector<std::vector<std::size_t>>& faces) {
  for (long f = 0; f < counts[1]; ++f) {
    const std::size_t li = first + 1 + static_cast<std::size_t>(counts[0] + f);
    const auto& line = off.lines[li];
    const auto k = parse_integer(line[0]);
    if (!k || *k < 1 || static_cast<std::uint64_t>(*k) + 1 > line.size())
      throw InputError(off.where(li) + "face " + std::to_string(f + 1) + " declares '" + line[0] + "' vertices and lists " +
                       std::to_string(line.size() - 1) + " numbers");
    std::vector<std::size_t> face;
    for (std::size_t c = 1; c <= static_cast<std::size_t>(*k); ++c) {
      const auto index = parse_integer(line[c]);
      if (!index || *index < 0 || *index >= counts[0])
        throw InputError(off.where(li) + "face " + std::to_string(f + 1) + " refers to vertex '" + line[c].substr(0, 40) +
                         "', the file has " + std::to_string(counts[0]) + " vertices (0-based indices)");
      face.push_back(static_cast<std::size_t>(*index));
    }
    faces.push_back(std::move(face));
  }
}

/// OFF: reads and validates the whole file (header counts against the lines it has, every vertex
/// a finite decimal, every face's indices in range). STL: checks a binary STL's triangle count
/// against its size and its floats for NaN/infinity before CGAL reads it (and reserves memory).
/// Returns true when it has read the file itself (OFF: points and faces filled in); false for an
/// STL, which it only prechecks and leaves to CGAL.
bool read_or_precheck(const std::string& path, const std::string& ext, std::vector<P3>& points,
                      std::vector<std::vector<std::size_t>>& faces) {
  const std::string text = read_file(path);
  if (ext == ".stl" || ext == ".STL") {
    const bool ascii = text.compare(0, 5, "solid") == 0 && text.find('\0') == std::string::npos;
    if (!ascii) precheck_binary_stl(path, text);
    return false;
  }
  // OFF: "OFF", then "V F E", V vertex lines, F face lines "k i1 .. ik"; '#' comments.
  const OffLines off = off_tokens(path, text);
  long counts[3];
  const std::size_t first = read_off_header(off, counts);
  read_off_vertices(off, first, counts[0], points);
  read_off_faces(off, first, counts, faces);
  return true;
}

}  // namespace

std::unique_ptr<Interface<3>> load_mesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": mesh: cannot read: no such file");
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".off" && ext != ".OFF" && ext != ".stl" && ext != ".STL")
    throw InputError(path + ": mesh: expected an OFF (.off) or STL (.stl) file");
  // OFF is read here, by the same code that validates it: CGAL's OFF scanner reads the header and
  // the lines differently from any precheck (tests/fuzz/fuzz_mesh: "OFF#4 4 0" is a header with
  // counts for CGAL and a comment here, and a face "-1 ..." then converted -1.0 to size_t, UB).
  std::vector<P3> points;
  std::vector<std::vector<std::size_t>> faces;
  if (!read_or_precheck(path, ext, points, faces)) {
    // STL: CGAL reads into double points and the exact points are made here, after the finiteness
    // check: reading straight into the exact kernel converts every coordinate to a GMP rational as
    // it is read, and GMP raises SIGFPE on NaN or infinity. An STL that starts with "solid" but is
    // not valid ASCII is re-read by CGAL as binary (IO/STL.h), so no byte-level precheck can rule
    // that out (tests/fuzz/fuzz_mesh found it: "solid t" and NaN floats killed mfverify).
    std::vector<CGAL::Simple_cartesian<double>::Point_3> raw;
    bool ok = false;
    try {
      ok = CGAL::IO::read_polygon_soup(path, raw, faces, CGAL::parameters::verbose(false));
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) throw InputError(path + ": mesh: not a readable OFF or STL triangle mesh");
    points.reserve(raw.size());
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const auto& p = raw[k];
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
        throw InputError(path + ": mesh: vertex " + std::to_string(k) + " (0-based, in reading order) is not finite");
      points.emplace_back(p.x(), p.y(), p.z());  // exact: every double is a rational
    }
  }
  if (points.empty() || faces.empty()) throw InputError(path + ": mesh: not a readable OFF or STL triangle mesh");
  // Merge duplicate points (STL stores every triangle's corners separately).
  std::map<P3, std::size_t> index;
  std::vector<P3> unique;
  std::vector<std::size_t> remap(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto [it, fresh] = index.emplace(points[k], unique.size());
    if (fresh) unique.push_back(points[k]);
    remap[k] = it->second;
  }
  // Every face a non-degenerate triangle; every directed edge once, and its reverse once.
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> directed;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    auto& face = faces[f];
    if (face.size() != 3)
      throw InputError(path + ": mesh: face " + std::to_string(f + 1) + " has " + std::to_string(face.size()) + " vertices (only triangles)");
    for (auto& v : face) {
      if (v >= points.size()) throw InputError(path + ": mesh: face " + std::to_string(f + 1) + " refers to a missing vertex");
      v = remap[v];
    }
    if (CGAL::collinear(unique[face[0]], unique[face[1]], unique[face[2]]))
      throw InputError(path + ": mesh: face " + std::to_string(f + 1) + " is a degenerate triangle (collinear corners, first at " +
                       vertex_text(unique[face[0]]) + ")");
    for (int e = 0; e < 3; ++e) {
      const auto key = std::make_pair(face[static_cast<std::size_t>(e)], face[static_cast<std::size_t>((e + 1) % 3)]);
      if (++directed[key] > 1)
        throw InputError(path + ": mesh: not consistently oriented: the edge from " + vertex_text(unique[key.first]) + " to " +
                         vertex_text(unique[key.second]) + " is used twice in the same direction (face " + std::to_string(f + 1) + ")");
    }
  }
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first}))
      throw InputError(path + ": mesh: not closed: the edge from " + vertex_text(unique[e.first]) + " to " +
                       vertex_text(unique[e.second]) + " belongs to one triangle only (a boundary edge)");
  return std::make_unique<TriangleMesh>(path, std::move(unique), std::move(faces));
}

}  // namespace mfv::geometry
