#include "mfv/particles/columns.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>

namespace mfv {

namespace {

bool valid_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; });
}

[[noreturn]] void fail(const ParticleColumns& c, const Column& col, const std::string& what) {
  throw InputError(c.source + ": " + col.where + ": " + what);
}

[[noreturn]] void fail_at(const ParticleColumns& c, const Column& col, std::size_t i, long double v, const std::string& what) {
  fail(c, col, "particle " + std::to_string(i) + ": " + format_significant(v, 17) + " " + what);
}

std::string number_text(long double v) { return std::isnan(v) ? "nan" : format_significant(v, 17); }

}  // namespace

const Column* ParticleColumns::find(const std::string& name) const {
  for (const auto& col : columns)
    if (col.name == name) return &col;
  return nullptr;
}

void drop_zero_axes(ParticleColumns& c) {
  for (const char* axis : {"z", "y"}) {
    const auto it = std::find_if(c.columns.begin(), c.columns.end(), [&](const Column& col) { return col.name == axis; });
    if (it == c.columns.end()) continue;
    if (std::string(axis) == "y" && c.find("z")) return;  // y stays when z does
    if (!std::all_of(it->values.begin(), it->values.end(), [](long double v) { return v == 0; })) return;
    c.columns.erase(it);
  }
}

int columns_dimension(const ParticleColumns& c) {
  if (!c.find("x")) throw InputError(c.source + ": no coordinate 'x' (the positions: points, or columns x [, y [, z]])");
  if (c.find("z") && !c.find("y")) throw InputError(c.source + ": a coordinate 'z' without 'y'");
  return c.find("z") ? 3 : c.find("y") ? 2 : 1;
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> particles_from_columns(const ParticleColumns& c) {
  const int dim = columns_dimension(c);
  if (dim != Dim) throw InputError(c.source + ": " + std::to_string(dim) + " coordinates, expected " + std::to_string(Dim));
  const std::size_t n = c.size();
  for (std::size_t k = 0; k < c.columns.size(); ++k) {
    const Column& col = c.columns[k];
    if (!valid_name(col.name))
      fail(c, col, "'" + col.name + "' is not a column name (letters, digits and '_', not starting with a digit; docs/formats.md)");
    for (std::size_t l = 0; l < k; ++l)
      if (c.columns[l].name == col.name) fail(c, col, "a second column named '" + col.name + "'");
    if (col.values.size() != n)
      fail(c, col, std::to_string(col.values.size()) + " values, the first column (" + c.columns.front().where + ") has " +
                       std::to_string(n));
  }
  if (n == 0) throw InputError(c.source + ": no particles");
  const Column *volume = c.find("volume"), *mass = c.find("mass"), *density = c.find("density");
  if (volume && (mass || density)) fail(c, *volume, "give either 'volume' or 'mass' and 'density', not both");
  if (!volume && !mass && !density) throw InputError(c.source + ": no 'volume' (or 'mass' and 'density') among the columns");
  if (!volume && !mass) fail(c, *density, "'density' given without 'mass'");
  if (!volume && !density) fail(c, *mass, "'mass' given without 'density'");
  const auto finite = [&](const Column& col) {
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(col.values[i])) fail(c, col, "particle " + std::to_string(i) + ": " + number_text(col.values[i]) + " is not a finite number");
  };
  const auto positive = [&](const Column& col) {
    finite(col);
    for (std::size_t i = 0; i < n; ++i)
      if (!(col.values[i] > 0)) fail_at(c, col, i, col.values[i], "is not positive");
  };
  ParticleSet<Dim, Scalar> set;
  set.positions.resize(n);
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < Dim; ++a) {
    const Column& col = *c.find(axes[a]);
    finite(col);
    for (std::size_t i = 0; i < n; ++i) set.positions[i][a] = static_cast<Scalar>(col.values[i]);
  }
  set.volumes.resize(n);
  if (volume) {
    positive(*volume);
    for (std::size_t i = 0; i < n; ++i) set.volumes[i] = static_cast<Scalar>(volume->values[i]);
  } else {
    positive(*mass);
    positive(*density);
    for (std::size_t i = 0; i < n; ++i) {
      set.volumes[i] = static_cast<Scalar>(mass->values[i]) / static_cast<Scalar>(density->values[i]);
      if (!(set.volumes[i] > 0) || !std::isfinite(set.volumes[i]))
        fail(c, *mass, "particle " + std::to_string(i) + ": mass / density is not a positive finite volume");
    }
  }
  set.sides.assign(n, 0);
  if (const Column* side = c.find("side")) {
    for (std::size_t i = 0; i < n; ++i) {
      const long double v = side->values[i];
      if (!(v == std::floor(v)) || v < INT_MIN || v > INT_MAX)
        fail(c, *side, "particle " + std::to_string(i) + ": " + number_text(v) + " is not an integer side label (32-bit)");
      set.sides[i] = static_cast<int>(v);
    }
    set.sides_given = true;
  }
  if (const Column* h = c.find("h")) {
    positive(*h);
    for (const long double v : h->values) set.h.push_back(static_cast<Scalar>(v));
  }
  if (const Column* kind = c.find("kind")) {
    for (std::size_t i = 0; i < n; ++i) {
      const long double v = kind->values[i];
      if (v != 0 && v != 1) fail(c, *kind, "particle " + std::to_string(i) + ": " + number_text(v) + " is not 0 (fluid) or 1 (wall)");
      set.wall.push_back(static_cast<char>(v != 0));
    }
  }
  for (const auto& col : c.columns) {
    const std::string& name = col.name;
    if (name == "x" || name == "y" || name == "z" || name == "volume" || name == "mass" || name == "density" || name == "side" ||
        name == "h" || name == "kind")
      continue;
    finite(col);
    auto& out = set.set_field(name);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<Scalar>(col.values[i]);
  }
  // Coincident particles make r_ij = 0 for j != i: refused, naming both.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    for (int d = 0; d < Dim; ++d)
      if (set.positions[a][d] != set.positions[b][d]) return set.positions[a][d] < set.positions[b][d];
    return a < b;
  });
  for (std::size_t k = 1; k < n; ++k)
    if (set.positions[order[k]] == set.positions[order[k - 1]])
      throw InputError(c.source + ": particle " + std::to_string(std::max(order[k], order[k - 1])) + " is at the same position as particle " +
                       std::to_string(std::min(order[k], order[k - 1])));
  set.provenance.push_back("read from " + c.source);
  return set;
}

template <int Dim, typename Scalar>
ParticleColumns columns_of(const ParticleSet<Dim, Scalar>& p) {
  ParticleColumns c;
  const auto add = [&](const std::string& name, bool integer, const auto& value) { add_column(c, name, integer, p.size(), value); };
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < Dim; ++a) add(axes[a], false, [&](std::size_t i) { return p.positions[i][a]; });
  add("volume", false, [&](std::size_t i) { return p.volumes[i]; });
  add("side", true, [&](std::size_t i) { return p.sides[i]; });
  if (!p.h.empty()) add("h", false, [&](std::size_t i) { return p.h[i]; });
  if (!p.wall.empty()) add("kind", true, [&](std::size_t i) { return p.wall[i] != 0 ? 1 : 0; });
  for (std::size_t f = 0; f < p.field_names.size(); ++f) add(p.field_names[f], false, [&](std::size_t i) { return p.fields[f][i]; });
  return c;
}

template ParticleSet<1, double> particles_from_columns<1, double>(const ParticleColumns&);
template ParticleSet<2, double> particles_from_columns<2, double>(const ParticleColumns&);
template ParticleSet<3, double> particles_from_columns<3, double>(const ParticleColumns&);
template ParticleSet<1, long double> particles_from_columns<1, long double>(const ParticleColumns&);
template ParticleSet<2, long double> particles_from_columns<2, long double>(const ParticleColumns&);
template ParticleSet<3, long double> particles_from_columns<3, long double>(const ParticleColumns&);
template ParticleColumns columns_of<1, double>(const ParticleSet<1, double>&);
template ParticleColumns columns_of<2, double>(const ParticleSet<2, double>&);
template ParticleColumns columns_of<3, double>(const ParticleSet<3, double>&);
template ParticleColumns columns_of<1, long double>(const ParticleSet<1, long double>&);
template ParticleColumns columns_of<2, long double>(const ParticleSet<2, long double>&);
template ParticleColumns columns_of<3, long double>(const ParticleSet<3, long double>&);

}  // namespace mfv
