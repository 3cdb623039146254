#include "mfv/verify/suite/suite.hpp"
#include "mfv/particles/periodic.hpp"

#include "mfv/verify/schemes/registry.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/schemes/scheme.hpp"

#include <toml++/toml.h>

#include <fnmatch.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

namespace mfv::verify {

namespace {

/// Reads the keys of one TOML table with type checks and positions, and refuses unknown keys.
class Reader {
 public:
  Reader(const toml::table& t, const std::string& file, const std::vector<std::string>& lines, std::string where)
      : t_(t), file_(file), lines_(lines), where_(std::move(where)) {}

  long line() const { return static_cast<long>(t_.source().begin.line); }
  bool has(const std::string& key) const { return t_.contains(key); }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const toml::node* n = t_.get(key);
    const long ln = n ? static_cast<long>(n->source().begin.line) : line();
    throw InputError::at(file_, ln, "", where_ + (key.empty() ? "" : ": key '" + key + "'") + ": " + what);
  }

  const toml::node* node(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }

  std::optional<std::string> string(const std::string& key) {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail(key, "expected a string");
    return std::string(*n->value<std::string_view>());
  }
  std::string required_string(const std::string& key) {
    auto s = string(key);
    if (!s) fail(key, "missing (required)");
    return *s;
  }
  std::optional<long> integer(const std::string& key, long lo, long hi) {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_integer()) fail(key, "expected an integer");
    const long v = static_cast<long>(*n->value<std::int64_t>());
    if (v < lo || v > hi) fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
    return v;
  }
  std::optional<bool> boolean(const std::string& key) {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) fail(key, "expected true or false");
    return *n->value<bool>();
  }
  /// A number at full long double precision: re-read from the file's text (toml++ stores floats
  /// as double, which would turn 0.1 into 0.1000000000000000055511).
  Real number_of(const toml::node& n, const std::string& key) const {
    if (!n.is_number()) fail(key, "expected a number");
    const auto& src = n.source();
    if (src.begin.line == src.end.line && src.begin.line >= 1 && src.begin.line <= lines_.size()) {
      const std::string& text = lines_[src.begin.line - 1];
      const std::size_t b = src.begin.column - 1, e = std::min<std::size_t>(src.end.column - 1, text.size());
      if (b < e) {
        std::string token;
        for (const char c : text.substr(b, e - b))
          if (c != '_') token += c;
        if (const auto v = parse_number<Real>(trim(token))) return *v;
      }
    }
    const double v = n.is_integer() ? static_cast<double>(*n.value<std::int64_t>()) : *n.value<double>();
    if (!std::isfinite(v)) fail(key, "expected a finite number");
    return v;
  }
  std::optional<Real> number(const std::string& key) {
    const auto* n = node(key);
    if (!n) return std::nullopt;
    return number_of(*n, key);
  }
  std::vector<std::string> strings(const std::string& key) {
    const auto* n = node(key);
    if (!n) return {};
    if (n->is_string()) return {std::string(*n->value<std::string_view>())};
    if (!n->is_array()) fail(key, "expected a string or an array of strings");
    std::vector<std::string> out;
    for (const auto& e : *n->as_array()) {
      if (!e.is_string()) fail(key, "expected an array of strings");
      out.emplace_back(*e.value<std::string_view>());
    }
    return out;
  }
  std::vector<Real> numbers(const std::string& key) {
    const auto* n = node(key);
    if (!n) return {};
    if (n->is_number()) return {number_of(*n, key)};
    if (!n->is_array()) fail(key, "expected a number or an array of numbers");
    std::vector<Real> out;
    for (const auto& e : *n->as_array()) out.push_back(number_of(e, key));
    return out;
  }
  const toml::table* table(const std::string& key) {
    const auto* n = node(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, "expected a table");
    return n->as_table();
  }
  /// Refuses every key that is not allowed (called first, so that a misspelt key is named as
  /// such rather than reported as a missing one).
  void reject_unknown(const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError::at(file_, static_cast<long>(v.source().begin.line), "",
                           where_ + ": unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
  /// Refuses every key that was not read.
  void finish(const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (used_.count(key)) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError::at(file_, static_cast<long>(v.source().begin.line), "",
                           where_ + ": unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
  const std::string& where() const { return where_; }
  const std::string& file() const { return file_; }
  const std::vector<std::string>& lines() const { return lines_; }

 private:
  const toml::table& t_;
  const std::string& file_;
  const std::vector<std::string>& lines_;
  std::string where_;
  std::set<std::string> used_;
};

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

toml::table parse_toml(const std::string& path, const std::string& text) {
  // Named here, before toml++ sees the bytes: a UTF-16 file, invalid UTF-8, a NUL byte.
  const std::string_view body = check_utf8_text(text, path);
  if (const auto nul = body.find('\0'); nul != std::string_view::npos) {
    const auto before = body.substr(0, nul);
    const auto line = 1 + std::count(before.begin(), before.end(), '\n');
    const auto line_start = before.rfind('\n');
    throw InputError::at(path, static_cast<long>(line), "",
                         "NUL byte at column " + std::to_string(nul - (line_start == std::string_view::npos ? 0 : line_start + 1) + 1) +
                             ": not a text file");
  }
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError::at(path, static_cast<long>(e.source().begin.line), "",
                         "TOML syntax error: " + std::string(e.description()));
  }
}

std::string resolve(const std::string& base_dir, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

bool valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

Tolerance read_tolerance(Reader& r) {
  r.reject_unknown({"relative", "absolute", "rationale", "measured"});
  Tolerance t;
  t.relative = static_cast<double>(r.number("relative").value_or(t.relative));
  t.absolute = static_cast<double>(r.number("absolute").value_or(t.absolute));
  if (!(t.relative >= 0) || !(t.absolute >= 0)) r.fail("", "relative and absolute must be non-negative");
  t.rationale = r.required_string("rationale");
  t.measured = r.string("measured").value_or("");
  r.finish({"relative", "absolute", "rationale", "measured"});
  return t;
}

InterfaceSpec read_interface(Reader& r, const std::string& dir) {
  InterfaceSpec f;
  f.source = r.file();
  f.type = r.required_string("type");
  std::vector<std::string> allowed{"type", "visibility"};
  static const std::map<std::string, std::vector<std::string>> keys{
      {"halfspace", {"normal", "offset"}}, {"sphere", {"center", "radius"}}, {"polygon", {"vertices", "file"}},
      {"crack", {"points"}}, {"mesh", {"file"}}};
  if (const auto it = keys.find(f.type); it != keys.end()) {
    auto all = allowed;
    all.insert(all.end(), it->second.begin(), it->second.end());
    r.reject_unknown(all);
  }
  const auto point_list = [&](const std::string& key, std::size_t dim) {
    const auto* n = r.node(key);
    if (!n || !n->is_array()) r.fail(key, "expected an array of points, e.g. [[0, 0], [1, 0]]");
    std::vector<std::vector<Real>> out;
    for (const auto& e : *n->as_array()) {
      if (!e.is_array() || e.as_array()->size() != dim) r.fail(key, "every point needs " + std::to_string(dim) + " coordinates");
      std::vector<Real> p;
      for (const auto& c : *e.as_array()) p.push_back(r.number_of(c, key));
      out.push_back(p);
    }
    return out;
  };
  if (f.type == "halfspace") {
    f.normal = r.numbers("normal");
    if (f.normal.empty() || f.normal.size() > 3) r.fail("normal", "expected 1 to 3 components");
    if (std::all_of(f.normal.begin(), f.normal.end(), [](Real v) { return v == 0; }))
      r.fail("normal", "the normal is zero (it must be non-zero)");
    f.offset = r.number("offset").value_or(0);
    allowed.insert(allowed.end(), {"normal", "offset"});
  } else if (f.type == "sphere") {
    f.center = r.numbers("center");
    if (f.center.empty() || f.center.size() > 3) r.fail("center", "expected 1 to 3 coordinates");
    f.radius = r.number("radius").value_or(0);
    if (!(f.radius > 0)) r.fail("radius", "expected a positive radius");
    allowed.insert(allowed.end(), {"center", "radius"});
  } else if (f.type == "polygon") {
    if (r.has("file")) f.file = resolve(dir, *r.string("file"));
    else {
      f.points = point_list("vertices", 2);
      if (f.points.size() < 3) r.fail("vertices", "a polygon needs at least 3 vertices, got " + std::to_string(f.points.size()));
    }
    allowed.insert(allowed.end(), {"vertices", "file"});
  } else if (f.type == "crack") {
    f.points = point_list("points", 2);
    if (f.points.size() < 2) r.fail("points", "a crack needs at least 2 points, got " + std::to_string(f.points.size()));
    allowed.push_back("points");
  } else if (f.type == "mesh") {
    f.file = resolve(dir, r.required_string("file"));
    allowed.push_back("file");
  } else {
    r.fail("type", "unknown interface type '" + f.type + "' (known: halfspace, sphere, polygon, crack, mesh)");
  }
  f.visibility = r.boolean("visibility");
  r.finish(allowed);
  return f;
}

const std::vector<std::string> kCaseKeys{"name", "generator", "file", "h5_group", "dimension", "count", "dx", "perturbation", "seed",
                                         "grading", "interface", "on_interface", "m", "n", "kernels", "h", "h_over_dx",
                                         "support_over_dx", "classes", "shuffle", "periodic", "h_per_particle", "h_modes",
                                         "step", "walls", "radius"};

/// `periodic`: the axes of a lattice (["x", "y"]: its box is [0, count dx)), or a particle file's
/// box as AXIS=LO:HI,... (the syntax of `mfverify eval --periodic`).
void read_periodic(Reader& r, const toml::node& n, CaseSpec& c) {
  if (c.generator == "lattice") {
    if (!n.is_array()) r.fail("periodic", "on a lattice: expected an array of axes, e.g. [\"x\", \"y\"] (the box is [0, count dx))");
    try {
      c.periodic = periodic_axes(r.strings("periodic"), c.dimension, "lattice");
    } catch (const InputError& e) {
      r.fail("periodic", e.what());
    }
    if (!c.is_periodic()) r.fail("periodic", "no axis given");
    if (c.grading != 1 || c.step > 1) r.fail("periodic", "a graded lattice is not periodic (grading and step must be 1)");
  } else if (c.generator.empty()) {
    if (!n.is_string()) r.fail("periodic", "for a particle file: expected the box as AXIS=LO:HI,... (e.g. \"x=0:1,y=0:1\")");
    const auto text = r.string("periodic");
    PeriodicBox<3> box;
    try {
      box = parse_periodic<3>(*text, "");
    } catch (const InputError& e) {
      r.fail("periodic", e.what());
    }
    c.periodic = box.periodic;
    for (std::size_t a = 0; a < 3; ++a) c.periodic_lo[a] = box.lo[a], c.periodic_hi[a] = box.hi[a];
  } else {
    r.fail("periodic", "the seed layouts are not periodic");
  }
  if (c.interface) r.fail("periodic", "not with an interface (an interface is not periodic)");
}

CaseSpec read_case(Reader& r, const std::string& dir) {
  r.reject_unknown(kCaseKeys);
  CaseSpec c;
  c.line = r.line();
  c.name = r.required_string("name");
  if (!valid_name(c.name)) r.fail("name", "expected letters, digits, '-', '_' or '.'");
  const auto generator = r.string("generator");
  const auto file = r.string("file");
  if (generator.has_value() == file.has_value()) r.fail(generator ? "file" : "generator", "give exactly one of 'generator' and 'file'");
  if (file) {
    c.file = resolve(dir, *file);
    std::error_code ec;
    if (!std::filesystem::exists(c.file, ec)) r.fail("file", "no such file: " + c.file);
    if (const auto group = r.string("h5_group")) c.h5_group = *group;
  } else {
    if (r.has("h5_group")) r.fail("h5_group", "only for a case read from an HDF5 file (file = \"P.h5\")");
    c.generator = *generator;
    static const std::set<std::string> known{"lattice", "circle", "seed-fig2", "seed-fig4", "seed-fig5", "seed-fig6", "seed-fig8"};
    if (!known.count(c.generator))
      r.fail("generator",
             "unknown generator '" + c.generator + "' (known: lattice, circle, seed-fig2, seed-fig4, seed-fig5, seed-fig6, seed-fig8)");
  }
  if (c.generator == "lattice") {
    c.dimension = static_cast<int>(r.integer("dimension", 1, 3).value_or(0));
    if (c.dimension == 0) r.fail("dimension", "missing (required for a lattice)");
    const auto counts = r.numbers("count");
    if (counts.size() != 1 && counts.size() != static_cast<std::size_t>(c.dimension))
      r.fail("count", "expected 1 or " + std::to_string(c.dimension) + " particle counts");
    for (int a = 0; a < c.dimension; ++a) {
      const Real v = counts[counts.size() == 1 ? 0 : static_cast<std::size_t>(a)];
      if (v != std::floor(v) || v < 2 || v > 1000)
        r.fail("count", "expected integers between 2 and 1000, got " + format_roundtrip(v));
      c.count.push_back(static_cast<int>(v));
    }
    c.dx = r.number("dx").value_or(0);
    if (!(c.dx > 0)) r.fail("dx", "expected a positive spacing (required for a lattice)");
    c.perturbation = r.number("perturbation").value_or(0);
    if (!(c.perturbation >= 0) || c.perturbation >= 0.5L) r.fail("perturbation", "expected a fraction of dx in [0, 0.5)");
    c.seed = static_cast<std::uint64_t>(r.integer("seed", 0, std::numeric_limits<long>::max()).value_or(1));
    c.grading = r.number("grading").value_or(1);
    if (!(c.grading >= 1) || c.grading > 2) r.fail("grading", "expected a spacing ratio in [1, 2]");
    c.step = static_cast<int>(r.integer("step", 1, 4).value_or(1));
    if (c.step > 1 && c.grading != 1) r.fail("step", "a sharp grading (step) and a smooth one (grading) together are not supported");
    if (c.step > 1)
      for (std::size_t a = 0; a < c.count.size(); ++a)
        if (c.count[a] % (a == 0 ? 2 * c.step : c.step) != 0)
          r.fail("step", "the count along x must be a multiple of 2 step (" + std::to_string(2 * c.step) + "), the others of step (" +
                             std::to_string(c.step) + "); got " + std::to_string(c.count[a]));
    c.walls = static_cast<int>(r.integer("walls", 0, 3).value_or(0));
    if (c.walls > 0 && (c.grading != 1 || c.step > 1)) r.fail("walls", "wall layers need a uniform lattice (grading and step 1)");
  } else if (c.generator == "circle") {
    c.dimension = static_cast<int>(r.integer("dimension", 2, 3).value_or(0));
    if (c.dimension == 0) r.fail("dimension", "missing (required for a circle: 2, or 3 for a ball)");
    c.dx = r.number("dx").value_or(0);
    if (!(c.dx > 0)) r.fail("dx", "expected a positive spacing (required for a circle)");
    c.radius = r.number("radius").value_or(0);
    if (!(c.radius > 2 * c.dx) || c.radius > 1000 * c.dx) r.fail("radius", "expected a radius between 2 dx and 1000 dx");
    c.walls = static_cast<int>(r.integer("walls", 0, 3).value_or(0));
    c.perturbation = r.number("perturbation").value_or(0);
    if (!(c.perturbation >= 0) || c.perturbation >= 0.5L) r.fail("perturbation", "expected a fraction of dx in [0, 0.5)");
    c.seed = static_cast<std::uint64_t>(r.integer("seed", 0, std::numeric_limits<long>::max()).value_or(1));
  } else if (!c.generator.empty()) {
    c.dimension = c.generator == "seed-fig8" ? 2 : 1;
    c.m = r.number("m").value_or(0);
    c.n = r.number("n").value_or(0);
  } else {
    c.dimension = 0;  // from the file's header, when it is read
  }
  if (const auto* n = r.node("interface")) {
    if (!c.generator.empty() && c.generator != "lattice") r.fail("interface", "the seed layouts carry their own sides");
    if (n->is_string()) {
      c.interface = load_interface_file(resolve(dir, std::string(*n->value<std::string_view>())));
    } else if (n->is_table()) {
      Reader ir(*n->as_table(), r.file(), r.lines(), r.where() + ": interface");
      c.interface = read_interface(ir, dir);
    } else {
      r.fail("interface", "expected a table or the path of an interface file");
    }
    const int d = c.interface->dimension();
    if (d != 0 && c.dimension != 0 && d != c.dimension)
      r.fail("interface", "a " + std::to_string(d) + "D interface (" + c.interface->type + ") in a " + std::to_string(c.dimension) + "D case");
  }
  c.on_interface = r.boolean("on_interface").value_or(false);
  if (r.has("shuffle")) c.shuffle = static_cast<std::uint64_t>(*r.integer("shuffle", 0, std::numeric_limits<long>::max()));
  if (c.on_interface && !c.interface) r.fail("on_interface", "needs an interface");
  if (c.on_interface && c.generator != "lattice") r.fail("on_interface", "needs a lattice (dx sets the spacing of the added particles)");
  c.kernels = r.strings("kernels");
  if (c.kernels.empty()) r.fail("kernels", "missing (required): an array of kernel names");
  for (const auto& k : c.kernels) {
    try {
      Kernel::from_name(k);
    } catch (const InputError& e) {
      r.fail("kernels", e.what());
    }
  }
  c.h_per_particle = r.boolean("h_per_particle").value_or(false);
  for (const auto& m : r.strings("h_modes")) {
    try {
      c.h_modes.push_back(parse_h_mode(m, "h_modes"));
    } catch (const InputError& e) {
      r.fail("h_modes", e.what());
    }
  }
  if (!c.h_modes.empty() && !c.h_per_particle) r.fail("h_modes", "applies to h_per_particle = true only");
  if (c.h_per_particle && c.h_modes.empty()) c.h_modes.push_back(HMode::gather);
  if (c.h_per_particle && !c.generator.empty() && c.generator != "lattice" && c.generator != "circle")
    r.fail("h_per_particle", "the seed layouts have one h (a lattice, a circle or a particle file with an h column)");
  int rules = 0;
  if (const auto h = r.number("h")) {
    c.h_rule = CaseSpec::HRule::absolute;
    c.h_value = *h;
    ++rules;
  }
  if (const auto h = r.number("h_over_dx")) {
    c.h_rule = CaseSpec::HRule::over_dx;
    c.h_value = *h;
    ++rules;
  }
  if (const auto h = r.number("support_over_dx")) {
    c.h_rule = CaseSpec::HRule::support_over_dx;
    c.h_value = *h;
    ++rules;
  }
  if (c.h_per_particle && c.generator.empty()) {
    if (rules != 0) r.fail("h_per_particle", "a particle file's h comes from its h column: give no 'h', 'h_over_dx' or 'support_over_dx'");
    c.h_rule = CaseSpec::HRule::absolute;
    c.h_value = 1;  // nominal: the file's column decides
    rules = 1;
  }
  if (c.h_per_particle && c.h_rule == CaseSpec::HRule::absolute && !c.generator.empty())
    r.fail("h_per_particle", "on a lattice h_j = h_over_dx V_j^(1/d) (h proportional to the local spacing): give 'h_over_dx' or 'support_over_dx'");
  if (rules != 1) r.fail("h", "give exactly one of 'h', 'h_over_dx', 'support_over_dx'");
  if (!(c.h_value > 0)) r.fail("h", "must be positive");
  if (c.h_rule != CaseSpec::HRule::absolute && c.generator != "lattice" && c.generator != "circle")
    r.fail("h_over_dx", "'h_over_dx' and 'support_over_dx' need a lattice or a circle (dx); give 'h'");
  if (const auto* n = r.node("periodic")) read_periodic(r, *n, c);
  for (const auto& name : r.strings("classes")) {
    const auto cls = particle_class_from_string(name);
    if (!cls) r.fail("classes", "unknown class '" + name + "' (known: interior-uniform, interior-perturbed, boundary, corner, interface, near-wall)");
    c.classes.push_back(*cls);
  }
  if (c.classes.empty()) c.classes = all_particle_classes();
  r.finish(kCaseKeys);
  return c;
}

SchemeSpec read_scheme(Reader& r) {
  r.reject_unknown({"name", "claims", "piecewise", "conservative", "adjoint"});
  SchemeSpec s;
  s.line = r.line();
  s.name = r.required_string("name");
  if (!known_scheme(s.name)) {
    try {
      make_scheme<1, Real>(s.name);  // its message names the known schemes
    } catch (const InputError& e) {
      r.fail("name", std::string(e.what()) + (plugin_scheme_names().empty() ? "" : "; plugin schemes: " + [] {
                       std::string l;
                       for (const auto& n : plugin_scheme_names()) l += (l.empty() ? "" : ", ") + n;
                       return l;
                     }()));
    }
  }
  if (const auto* t = r.table("claims")) {
    for (const auto& [k, v] : *t) {
      if (!v.is_integer() || *v.value<std::int64_t>() < -1 || *v.value<std::int64_t>() > 3)
        r.fail("claims", "claim for '" + std::string(k.str()) + "' must be an integer degree from -1 (none) to 3");
      s.claims[std::string(k.str())] = static_cast<int>(*v.value<std::int64_t>());
    }
  }
  s.piecewise = r.boolean("piecewise");
  s.conservative = r.boolean("conservative");
  if (const auto adjoint = r.string("adjoint")) {
    if (!adjoint->empty() && !known_scheme(*adjoint)) r.fail("adjoint", "unknown scheme '" + *adjoint + "'");
    s.adjoint = *adjoint;
  }
  r.finish({"name", "claims", "piecewise", "conservative", "adjoint"});
  return s;
}

FieldSpec read_field(Reader& r) {
  FieldSpec f;
  const auto* n = r.node("field");
  if (n->is_string()) {
    const std::string s(*n->value<std::string_view>());
    if (s.rfind("eq", 0) == 0) f.seed_function = s;
    else f.everywhere = s;
    return f;
  }
  if (!n->is_table()) r.fail("field", "expected a polynomial, a seed function name or a table side -> polynomial");
  for (const auto& [k, v] : *n->as_table()) {
    const auto side = parse_integer(k.str());
    if (!side || !v.is_string()) r.fail("field", "expected entries \"SIDE\" = \"POLYNOMIAL\"");
    f.by_side[static_cast<int>(*side)] = std::string(*v.value<std::string_view>());
  }
  return f;
}

const std::vector<std::string> kCheckKeys{"type",  "cases",   "schemes", "kernels", "sample",   "particles", "file",     "field",
                                          "canary", "levels", "fixed_h", "band",    "expected", "two_sided", "decompose", "ties",
                                          "form", "operators", "divergence", "components"};

/// The keys every check has: its type and the globs of its scope.
CheckScope read_scope(Reader& r) {
  CheckScope c;
  c.line = r.line();
  if (r.has("cases")) c.cases = r.strings("cases");
  if (r.has("schemes")) c.schemes = r.strings("schemes");
  if (r.has("kernels")) c.kernels = r.strings("kernels");
  return c;
}

/// A check of type C with the given scope and its other fields at their defaults.
template <typename C>
C with_scope(const CheckScope& scope) {
  C c;
  static_cast<CheckScope&>(c) = scope;
  return c;
}

int read_sample(Reader& r) { return static_cast<int>(r.integer("sample", 0, 1000).value_or(4)); }

std::string read_check_file(Reader& r, const std::string& dir, const std::string& type) {
  const auto f = r.string("file");
  if (!f) r.fail("file", "missing (required for a " + type + " check)");
  return resolve(dir, *f);
}

FieldSpec read_check_field(Reader& r, const std::string& type) {
  if (!r.has("field")) r.fail("field", "missing (required for a " + type + " check)");
  return read_field(r);
}

/// `operators`: operator names (mfv/schemes/operator.hpp), each once, at least one.
std::vector<Operator> read_operators(Reader& r) {
  std::vector<Operator> ops;
  for (const auto& word : r.strings("operators")) {
    try {
      const Operator op = parse_operator(word);
      if (std::find(ops.begin(), ops.end(), op) == ops.end()) ops.push_back(op);
    } catch (const InputError& e) {
      r.fail("operators", e.what());
    }
  }
  if (ops.empty()) r.fail("operators", "expected at least one operator");
  return ops;
}

ConvergenceCheck read_convergence(Reader& r, const CheckScope& scope) {
  auto c = with_scope<ConvergenceCheck>(scope);
  if (r.has("operators")) c.operators = read_operators(r);
  bool scalar = false, vector = false;
  for (const Operator op : c.operators) (operator_components(op, 2) > 1 ? vector : scalar) = true;
  if (r.has("components")) {
    if (!vector) r.fail("components", "only for the divergence and curl (give them in 'operators')");
    for (const auto& text : r.strings("components")) {
      FieldSpec f;
      f.everywhere = text;
      c.components.push_back(f);
    }
    if (c.components.size() < 2 || c.components.size() > 3) r.fail("components", "expected one field per axis (2 or 3)");
  } else if (vector) {
    r.fail("components", "missing (required for the divergence and curl): one field per axis, e.g. [\"sin(x)\", \"cos(y)\"]");
  }
  if (r.has("field")) c.field = read_field(r);
  c.levels = static_cast<int>(r.integer("levels", 2, 12).value_or(c.levels));
  c.fixed_h = r.boolean("fixed_h").value_or(false);
  c.decompose = r.boolean("decompose").value_or(false);
  c.band = static_cast<double>(r.number("band").value_or(c.band));
  if (r.has("two_sided")) {
    c.two_sided = r.strings("two_sided");
    for (const auto& name : c.two_sided)
      if (!particle_class_from_string(name)) r.fail("two_sided", "unknown particle class '" + name + "'");
  }
  if (!(c.band > 0)) r.fail("band", "expected a positive width");
  if (const auto* t = r.table("expected"))
    for (const auto& [k, v] : *t) {
      if (!v.is_number()) r.fail("expected", "expected orders must be numbers");
      c.expected[std::string(k.str())] = static_cast<double>(r.number_of(v, "expected"));
    }
  if (scalar && !r.has("field")) r.fail("field", std::string("missing (required for a ") + c.type + " check)");
  return c;
}

/// The keys each check type reads (every one has type, cases, schemes, kernels).
const std::map<std::string, std::vector<std::string>> kCheckTypeKeys{
    {"reproduction", {"operators"}},
    {"moments", {"sample"}},
    {"reference", {"sample", "particles", "file", "field", "form"}},
    {"published", {"file"}},
    {"canary", {"canary"}},
    {"kernels", {}},
    {"decomposition", {"sample", "field"}},
    {"convergence", {"field", "levels", "fixed_h", "band", "expected", "two_sided", "decompose", "operators", "components"}},
    {"precision", {"sample"}},
    {"neighbors", {}},
    {"conditioning", {}},
    {"sides", {"ties"}},
    {"conservation", {}},
    {"adjoint", {"divergence"}}};

/// The scope keys of the check types that do not take all of cases, schemes and kernels.
const std::map<std::string, std::vector<std::string>> kScopeKeys{
    {"conditioning", {}}, {"sides", {"cases"}}, {"neighbors", {"cases", "kernels"}}};

/// Refuses a key of another check type (a misspelt key is refused before, as unknown).
void reject_inapplicable(Reader& r, const toml::table& t, const std::string& type) {
  std::vector<std::string> keys{"type"};
  const auto scope = kScopeKeys.find(type);
  if (scope == kScopeKeys.end()) keys.insert(keys.end(), {"cases", "schemes", "kernels"});
  else keys.insert(keys.end(), scope->second.begin(), scope->second.end());
  const auto& own = kCheckTypeKeys.at(type);
  keys.insert(keys.end(), own.begin(), own.end());
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    std::string list;
    for (const auto& a : keys) list += (list.empty() ? "" : ", ") + a;
    r.fail(key, "does not apply to a " + type + " check (its keys: " + list + ")");
  }
}

CheckSpec read_check(Reader& r, const toml::table& t, const std::string& dir) {
  r.reject_unknown(kCheckKeys);
  const std::string type = r.required_string("type");
  if (!kCheckTypeKeys.count(type))
    r.fail("type", "unknown check type '" + type +
                       "' (known: reproduction, moments, reference, published, canary, kernels, decomposition, convergence, "
                       "precision, neighbors, conditioning, sides, conservation, adjoint)");
  reject_inapplicable(r, t, type);
  CheckScope scope = read_scope(r);
  CheckSpec out;
  if (type == "reproduction") {
    auto c = with_scope<ReproductionCheck>(scope);
    if (r.has("operators")) c.operators = read_operators(r);
    out = c;
  } else if (type == "conservation") {
    out = with_scope<ConservationCheck>(scope);
  } else if (type == "adjoint") {
    auto c = with_scope<AdjointCheck>(scope);
    if (const auto d = r.string("divergence")) {
      if (!known_scheme(*d)) r.fail("divergence", "unknown scheme '" + *d + "'");
      c.divergence = *d;
    }
    out = c;
  } else if (type == "moments") {
    auto c = with_scope<MomentsCheck>(scope);
    c.sample = read_sample(r);
    out = c;
  } else if (type == "reference") {
    auto c = with_scope<ReferenceCheck>(scope);
    c.sample = read_sample(r);
    for (const Real v : r.numbers("particles")) {
      if (v != std::floor(v) || v < 0) r.fail("particles", "expected 0-based particle indices");
      c.particles.push_back(static_cast<long>(v));
    }
    c.file = read_check_file(r, dir, type);
    c.field = read_check_field(r, type);
    const std::string form = r.string("form").value_or("discrete");
    if (form != "discrete" && form != "continuous") r.fail("form", "expected 'discrete' or 'continuous', not '" + form + "'");
    c.continuous = form == "continuous";
    out = c;
  } else if (type == "published") {
    auto c = with_scope<PublishedCheck>(scope);
    c.file = read_check_file(r, dir, type);
    std::error_code ec;
    if (!std::filesystem::exists(c.file, ec)) r.fail("file", "no such file: " + c.file);
    out = c;
  } else if (type == "canary") {
    auto c = with_scope<CanaryCheck>(scope);
    c.canary = r.string("canary").value_or("");
    if (c.canary.empty()) r.fail("canary", "missing: the name of the broken scheme");
    out = c;
  } else if (type == "kernels") {
    out = with_scope<KernelsCheck>(scope);
  } else if (type == "decomposition") {
    auto c = with_scope<DecompositionCheck>(scope);
    c.sample = read_sample(r);
    c.field = read_check_field(r, type);
    out = c;
  } else if (type == "sides") {
    auto c = with_scope<SidesCheck>(scope);
    c.ties = r.integer("ties", 0, 1000000000).value_or(0);
    out = c;
  } else if (type == "conditioning") {
    out = with_scope<ConditioningCheck>(scope);
  } else if (type == "neighbors") {
    out = with_scope<NeighborsCheck>(scope);
  } else if (type == "precision") {
    auto c = with_scope<PrecisionCheck>(scope);
    c.sample = read_sample(r);
    out = c;
  } else {
    out = read_convergence(r, scope);
  }
  r.finish(kCheckKeys);
  return out;
}

template <typename F>
void for_each_table(Reader& top, const std::string& key, const std::string& what, F&& f) {
  const auto* n = top.node(key);
  if (!n) return;
  if (!n->is_array_of_tables()) top.fail(key, "expected [[" + key + "]] tables");
  int idx = 0;
  for (const auto& e : *n->as_array()) f(*e.as_table(), what + " " + std::to_string(++idx));
}

}  // namespace

InterfaceSpec load_interface_file(const std::string& path) {
  const std::string text = read_file(path);
  const auto lines = split_lines(text);
  const auto t = parse_toml(path, text);
  Reader r(t, path, lines, "interface");
  return read_interface(r, std::filesystem::path(path).parent_path().string());
}

TolerancePolicy load_tolerances(const std::string& path) {
  const std::string text = read_file(path);
  const auto lines = split_lines(text);
  const auto t = parse_toml(path, text);
  Reader r(t, path, lines, "tolerance policy");
  TolerancePolicy p;
  p.source = path;
  const auto quantity = [&](const std::string& key, Tolerance& out) {
    const auto* tab = r.table(key);
    if (!tab) r.fail(key, "missing [" + key + "] table");
    Reader q(*tab, path, lines, "tolerance policy: [" + key + "]");
    out = read_tolerance(q);
  };
  quantity("reproduction", p.reproduction);
  quantity("moments", p.moments);
  quantity("reference", p.reference);
  quantity("same_as", p.same_as);
  quantity("precision", p.precision);
  quantity("conditioning", p.conditioning);
  quantity("conservation", p.conservation);
  r.finish({"reproduction", "moments", "reference", "same_as", "precision", "conditioning", "conservation"});
  return p;
}

bool glob_matches(const std::string& pattern, const std::string& text) { return fnmatch(pattern.c_str(), text.c_str(), 0) == 0; }

bool any_glob(const std::vector<std::string>& patterns, const std::string& text) {
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return glob_matches(p, text); });
}

const SchemeSpec* find_scheme_spec(const Suite& suite, const std::string& name) {
  for (const auto& s : suite.schemes)
    if (s.name == name) return &s;
  return nullptr;
}

void adopt_schemes(Suite& suite, const std::vector<std::string>& names, bool keep_builtins) {
  // A suite that names one of the schemes is the user's own: it runs as it is.
  const bool own = std::any_of(suite.schemes.begin(), suite.schemes.end(), [&](const SchemeSpec& s) {
    return std::find(names.begin(), names.end(), s.name) != names.end();
  });
  if (!keep_builtins && !own) {
    std::erase_if(suite.schemes, [&](const SchemeSpec& s) { return std::find(names.begin(), names.end(), s.name) == names.end(); });
    std::erase_if(suite.checks, [](const CheckSpec& c) { return std::holds_alternative<CanaryCheck>(c); });
  }
  for (const auto& n : names) {
    if (std::any_of(suite.schemes.begin(), suite.schemes.end(), [&](const SchemeSpec& s) { return s.name == n; })) continue;
    SchemeSpec s;
    s.name = n;
    s.added = true;
    suite.schemes.push_back(s);
  }
}

Suite load_suite(const std::string& path) {
  const std::string text = read_file(path);
  const auto lines = split_lines(text);
  const auto t = parse_toml(path, text);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  Reader top(t, path, lines, "suite");
  Suite s;
  s.path = path;
  s.name = top.required_string("name");
  s.description = top.string("description").value_or("");
  const std::string tolerances = top.required_string("tolerances");
  s.tolerances = load_tolerances(resolve(dir, tolerances));
  s.tolerances.name = tolerances;
  std::set<std::string> case_names;
  for_each_table(top, "case", "case", [&](const toml::table& tab, const std::string& what) {
    const std::string name = tab.contains("name") && tab.get("name")->is_string()
                                 ? std::string(*tab.get("name")->value<std::string_view>()) : "";
    Reader named(tab, path, lines, name.empty() ? what : "case '" + name + "'");
    CaseSpec c = read_case(named, dir);
    // Per-particle h in several modes: one case per mode, NAME.MODE.
    std::vector<CaseSpec> expanded;
    if (!c.h_per_particle) expanded.push_back(c);
    for (const HMode m : c.h_modes) {
      expanded.push_back(c);
      expanded.back().h_mode = m;
      expanded.back().name = c.name + "." + to_string(m);
    }
    for (auto& e : expanded) {
      if (!case_names.insert(e.name).second)
        named.fail("name", e.name == c.name ? std::string("duplicate case name") : "duplicate case name '" + e.name + "' (NAME.MODE of its h_modes)");
      s.cases.push_back(std::move(e));
    }
  });
  for_each_table(top, "scheme", "scheme", [&](const toml::table& tab, const std::string& what) {
    Reader r(tab, path, lines, what);
    s.schemes.push_back(read_scheme(r));
  });
  for_each_table(top, "check", "check", [&](const toml::table& tab, const std::string& what) {
    Reader r(tab, path, lines, what);
    s.checks.push_back(read_check(r, tab, dir));
  });
  top.finish({"name", "description", "tolerances", "case", "scheme", "check"});
  if (s.cases.empty()) top.fail("case", "the suite has no [[case]]");
  if (s.checks.empty()) top.fail("check", "the suite has no [[check]]");
  return s;
}

}  // namespace mfv::verify
