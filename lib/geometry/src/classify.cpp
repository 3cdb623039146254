#include "mfv/geometry/classify.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mfv::geometry {

template <int Dim, typename Scalar>
std::vector<int> classify_sides(std::span<const Vec<Dim, Scalar>> points, const Interface<Dim>& interface) {
  std::vector<int> out(points.size());
  for (std::size_t j = 0; j < points.size(); ++j) out[j] = interface.side(points[j].template cast<Real>());
  return out;
}

template <int Dim, typename Scalar>
NeighborLists filter_by_visibility(const NeighborLists& neighbors, std::span<const Vec<Dim, Scalar>> points,
                                   const Interface<Dim>& interface, std::vector<int>* removed) {
  NeighborLists out;
  out.offsets.assign(neighbors.size() + 1, 0);
  if (removed) removed->assign(neighbors.size(), 0);
  for (std::size_t i = 0; i < neighbors.size(); ++i) {
    for (const Index j : neighbors.of(i)) {
      // Decide each pair once (j < i reuses the decision made for i < j) so that the lists stay
      // symmetric whatever the predicate's tie-breaking.
      const bool blocked = j != i && (j < i ? interface.blocks(points[j].template cast<Real>(), points[i].template cast<Real>())
                                            : interface.blocks(points[i].template cast<Real>(), points[j].template cast<Real>()));
      if (blocked) {
        if (removed) ++(*removed)[i];
        continue;
      }
      out.indices.push_back(j);
    }
    out.offsets[i + 1] = out.indices.size();
  }
  return out;
}

template <int Dim>
std::vector<std::pair<Real, Real>> support_region_intervals(const Interface<Dim>& interface, const Vec<Dim, Real>& centre,
                                                            Real radius, const Vec<Dim, Real>& a, const Vec<Dim, Real>& b) {
  // The chord of the open ball: |a - c + t (b - a)| < radius.
  const Vec<Dim, Real> d = b - a, e = a - centre;
  const Real qa = d.squaredNorm(), qb = 2 * d.dot(e), qc = e.squaredNorm() - radius * radius;
  if (qa == 0) return {};
  const Real disc = qb * qb - 4 * qa * qc;
  if (disc <= 0) return {};
  const Real s = std::sqrt(disc);
  const Real q = -Real(0.5) * (qb + (qb >= 0 ? s : -s));
  Real t0 = q / qa, t1 = qc / q;
  if (t0 > t1) std::swap(t0, t1);
  t0 = std::max(t0, Real(0));
  t1 = std::min(t1, Real(1));
  if (!(t0 < t1)) return {};
  std::vector<std::pair<Real, Real>> out;
  for (const auto& [u0, u1] : interface.inside_intervals(a, b)) {
    const Real lo = std::max(u0, t0), hi = std::min(u1, t1);
    if (lo < hi) out.emplace_back(lo, hi);
  }
  return out;
}

std::vector<Vec<2, Real>> read_vertices_csv(const std::string& path) {
  const std::string bytes = read_file(path);
  std::istringstream in(std::string(check_utf8_text(bytes, path)));  // UTF-8 (a BOM is dropped), not UTF-16
  std::string line;
  long number = 0;
  bool header = false;
  std::vector<Vec<2, Real>> out;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (std::size_t k = 0; k < line.size(); ++k) {
      const auto u = static_cast<unsigned char>(line[k]);
      if ((u < 0x20 && u != '\t') || u == 0x7F)
        throw InputError::at(path, number, "",
                             "unexpected control character (byte " + std::to_string(u) + ") at column " + std::to_string(k + 1) +
                                 ": not a text CSV file");
    }
    const auto body = trim(line);
    if (body.empty() || body.front() == '#') continue;
    if (!header) {
      if (body != "x,y" && body != "x, y") throw InputError::at(path, number, "", "expected the header 'x,y', got '" + std::string(body.substr(0, 40)) + "'");
      header = true;
      continue;
    }
    const auto comma = body.find(',');
    if (comma != std::string::npos && body.find(',', comma + 1) != std::string::npos)
      throw InputError::at(path, number, "", "expected two cells 'x,y', found " +
                                                 std::to_string(1 + std::count(body.begin(), body.end(), ',')));
    const auto x = comma == std::string::npos ? std::nullopt : parse_number<Real>(trim(body.substr(0, comma)));
    const auto y = comma == std::string::npos ? std::nullopt : parse_number<Real>(trim(body.substr(comma + 1)));
    if (comma == std::string::npos) throw InputError::at(path, number, "", "expected two cells 'x,y', found 1");
    if (!x)
      throw InputError::at(path, number, "x", "expected a finite number, got '" + std::string(trim(body.substr(0, comma)).substr(0, 40)) + "'");
    if (!y)
      throw InputError::at(path, number, "y", "expected a finite number, got '" + std::string(trim(body.substr(comma + 1)).substr(0, 40)) + "'");
    out.emplace_back(*x, *y);
  }
  if (!header) throw InputError::at(path, 0, "", "empty vertex file (expected the header 'x,y')");
  return out;
}

template std::vector<int> classify_sides<1, long double>(std::span<const Vec<1, long double>>, const Interface<1>&);
template std::vector<int> classify_sides<2, long double>(std::span<const Vec<2, long double>>, const Interface<2>&);
template std::vector<int> classify_sides<3, long double>(std::span<const Vec<3, long double>>, const Interface<3>&);
template std::vector<int> classify_sides<1, double>(std::span<const Vec<1, double>>, const Interface<1>&);
template std::vector<int> classify_sides<2, double>(std::span<const Vec<2, double>>, const Interface<2>&);
template std::vector<int> classify_sides<3, double>(std::span<const Vec<3, double>>, const Interface<3>&);
template NeighborLists filter_by_visibility<1, long double>(const NeighborLists&, std::span<const Vec<1, long double>>, const Interface<1>&, std::vector<int>*);
template NeighborLists filter_by_visibility<2, long double>(const NeighborLists&, std::span<const Vec<2, long double>>, const Interface<2>&, std::vector<int>*);
template NeighborLists filter_by_visibility<3, long double>(const NeighborLists&, std::span<const Vec<3, long double>>, const Interface<3>&, std::vector<int>*);
template NeighborLists filter_by_visibility<1, double>(const NeighborLists&, std::span<const Vec<1, double>>, const Interface<1>&, std::vector<int>*);
template NeighborLists filter_by_visibility<2, double>(const NeighborLists&, std::span<const Vec<2, double>>, const Interface<2>&, std::vector<int>*);
template NeighborLists filter_by_visibility<3, double>(const NeighborLists&, std::span<const Vec<3, double>>, const Interface<3>&, std::vector<int>*);
template std::vector<std::pair<Real, Real>> support_region_intervals<1>(const Interface<1>&, const Vec<1, Real>&, Real, const Vec<1, Real>&, const Vec<1, Real>&);
template std::vector<std::pair<Real, Real>> support_region_intervals<2>(const Interface<2>&, const Vec<2, Real>&, Real, const Vec<2, Real>&, const Vec<2, Real>&);
template std::vector<std::pair<Real, Real>> support_region_intervals<3>(const Interface<3>&, const Vec<3, Real>&, Real, const Vec<3, Real>&, const Vec<3, Real>&);

}  // namespace mfv::geometry
