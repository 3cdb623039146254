#include "mfv/particles/csv.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <type_traits>
#include <numeric>

namespace mfv {

namespace {

struct Line {
  long number;  // 1-based line number in the file
  std::string_view text;
};

/// Splits the text into non-comment, non-blank lines, checking the bytes as it goes.
std::vector<Line> data_lines(std::string_view text, const std::string& source) {
  text = check_utf8_text(text, source);  // a UTF-8 byte-order mark is dropped, UTF-16 refused
  std::vector<Line> out;
  long number = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    ++number;
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    for (std::size_t k = 0; k < line.size(); ++k) {
      const auto u = static_cast<unsigned char>(line[k]);
      if (u == '\r')
        throw InputError::at(source, number, "",
                             "carriage return inside a line (column " + std::to_string(k + 1) +
                                 "): lines must end with LF or CRLF, not CR alone");
      if ((u < 0x20 && u != '\t') || u == 0x7F)
        throw InputError::at(source, number, "",
                             "unexpected control character (byte " + std::to_string(u) + ") at column " +
                                 std::to_string(k + 1) + ": not a text CSV file");
    }
    const std::string_view body = trim(line);
    if (!body.empty() && body.front() != '#') out.push_back({number, line});
    if (last) break;
    start = end + 1;
  }
  return out;
}

std::vector<std::string_view> split_cells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      cells.push_back(trim(line.substr(start)));
      return cells;
    }
    cells.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (!alpha(name.front())) return false;
  return std::all_of(name.begin(), name.end(),
                     [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

/// Column roles decided from the header.
struct Layout {
  int dim = 0;
  int coord[3] = {-1, -1, -1};
  int volume = -1, mass = -1, density = -1, side = -1, h = -1, kind = -1;
  std::vector<int> field_columns;
  std::vector<std::string> names;
  long header_line = 0;
};

Layout parse_header(const std::vector<Line>& lines, const std::string& source) {
  if (lines.empty()) throw InputError::at(source, 0, "", "empty file: no header row");
  Layout layout;
  layout.header_line = lines.front().number;
  const long ln = layout.header_line;
  for (const auto cell : split_cells(lines.front().text)) {
    const std::string name(cell);
    if (!valid_name(cell))
      throw InputError::at(source, ln, "",
                           "header: invalid column name '" + name +
                               "' (expected letters, digits and '_', not starting with a digit)");
    if (std::find(layout.names.begin(), layout.names.end(), name) != layout.names.end())
      throw InputError::at(source, ln, name, "header: duplicate column name");
    const int c = static_cast<int>(layout.names.size());
    layout.names.push_back(name);
    if (name == "x") layout.coord[0] = c;
    else if (name == "y") layout.coord[1] = c;
    else if (name == "z") layout.coord[2] = c;
    else if (name == "volume") layout.volume = c;
    else if (name == "mass") layout.mass = c;
    else if (name == "density") layout.density = c;
    else if (name == "side") layout.side = c;
    else if (name == "h") layout.h = c;
    else if (name == "kind") layout.kind = c;
    else layout.field_columns.push_back(c);
  }
  if (layout.coord[0] < 0)
    throw InputError::at(source, ln, "x", "header: missing coordinate column 'x'");
  if (layout.coord[2] >= 0 && layout.coord[1] < 0)
    throw InputError::at(source, ln, "y", "header: column 'z' given without 'y'");
  layout.dim = layout.coord[2] >= 0 ? 3 : layout.coord[1] >= 0 ? 2 : 1;
  const bool has_md = layout.mass >= 0 || layout.density >= 0;
  if (layout.volume >= 0 && has_md)
    throw InputError::at(source, ln, "volume",
                         "header: give either 'volume' or 'mass' and 'density', not both");
  if (layout.volume < 0 && !has_md)
    throw InputError::at(source, ln, "volume",
                         "header: missing column 'volume' (or 'mass' and 'density')");
  if (has_md && layout.mass < 0)
    throw InputError::at(source, ln, "mass", "header: 'density' given without 'mass'");
  if (has_md && layout.density < 0)
    throw InputError::at(source, ln, "density", "header: 'mass' given without 'density'");
  return layout;
}

/// Whether text is a plain decimal number: [+-] digits [. digits] [e [+-] digits].
bool decimal_syntax(std::string_view t) {
  std::size_t k = 0, digits = 0;
  if (k < t.size() && (t[k] == '+' || t[k] == '-')) ++k;
  for (; k < t.size() && std::isdigit(static_cast<unsigned char>(t[k])); ++k) ++digits;
  if (k < t.size() && t[k] == '.')
    for (++k; k < t.size() && std::isdigit(static_cast<unsigned char>(t[k])); ++k) ++digits;
  if (digits == 0) return false;
  if (k < t.size() && (t[k] == 'e' || t[k] == 'E')) {
    ++k;
    if (k < t.size() && (t[k] == '+' || t[k] == '-')) ++k;
    std::size_t e = 0;
    for (; k < t.size() && std::isdigit(static_cast<unsigned char>(t[k])); ++k) ++e;
    if (e == 0) return false;
  }
  return k == t.size();
}

/// Why a cell that parse_number refused is not a number, for the message ("" when the text says it).
template <typename Scalar>
std::string why_not_a_number(std::string_view cell) {
  const std::string type = std::is_same_v<Scalar, double> ? "double" : "long double";
  if (decimal_syntax(cell)) {
    const long double v = std::strtold(std::string(cell).c_str(), nullptr);  // saturates: tells over- from underflow
    return std::fabs(v) > 1 ? " (too large: beyond the range of " + type + ")"
                            : " (too small: below the range of " + type + ", it would round to zero)";
  }
  std::string_view t = cell;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  if (t.size() < cell.size() && !t.empty() && (t.front() == '+' || t.front() == '-'))
    return " (two signs: at most one leading + or -)";
  if (t.size() > 1 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) return " (hexadecimal is not allowed, only decimal)";
  if (!cell.empty() && (cell.front() == '"' || cell.front() == '\'')) return " (quoted cells are not supported)";
  if (cell.size() > 40) return "";  // the message shows only the first 40 characters
  for (std::size_t n = cell.size(); n-- > 1;)
    if (decimal_syntax(cell.substr(0, n)))
      return " (unexpected characters after the number '" + std::string(cell.substr(0, n)) + "')";
  return "";
}

template <typename Scalar>
Scalar number_cell(std::string_view cell, const std::string& source, long line,
                   const std::string& column, bool positive) {
  const auto v = parse_number<Scalar>(cell);
  const std::string shown = cell.size() > 40 ? std::string(cell.substr(0, 40)) + "..." : std::string(cell);
  if (cell.empty()) throw InputError::at(source, line, column, "empty cell, expected a number");
  if (!v) {
    // Say why when the cell spells a non-finite value (nan, -inf, Infinity, ...).
    std::string lower;
    for (const char c : cell)
      if (c != '+' && c != '-') lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool non_finite = lower == "nan" || lower == "inf" || lower == "infinity";
    throw InputError::at(source, line, column, "expected a finite number, got '" + shown + "'" +
                                                   (non_finite ? " (NaN and infinity are not allowed)"
                                                               : why_not_a_number<Scalar>(cell)));
  }
  if (positive && !(*v > Scalar(0)))
    throw InputError::at(source, line, column, "expected a positive number, got '" + shown + "'");
  return *v;
}

}  // namespace

int particle_csv_dimension(std::string_view text, const std::string& source) {
  return parse_header(data_lines(text, source), source).dim;
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> parse_particle_csv(std::string_view text, const std::string& source) {
  const auto lines = data_lines(text, source);
  const Layout layout = parse_header(lines, source);
  if (layout.dim != Dim)
    throw InputError::at(source, layout.header_line, "",
                         "header declares " + std::to_string(layout.dim) +
                             " coordinate columns, expected " + std::to_string(Dim));
  if (lines.size() < 2)
    throw InputError::at(source, 0, "",
                         "no particle rows after the header (line " + std::to_string(layout.header_line) + ")");
  ParticleSet<Dim, Scalar> set;
  for (const int c : layout.field_columns) {
    set.field_names.push_back(layout.names[static_cast<std::size_t>(c)]);
    set.fields.emplace_back();
    set.fields.back().reserve(lines.size() - 1);
  }
  set.positions.reserve(lines.size() - 1);
  std::vector<long> line_of;
  line_of.reserve(lines.size() - 1);
  const std::size_t n_columns = layout.names.size();
  for (std::size_t l = 1; l < lines.size(); ++l) {
    const long ln = lines[l].number;
    const auto cells = split_cells(lines[l].text);
    if (cells.size() < n_columns)
      throw InputError::at(source, ln, layout.names[cells.size()],
                           "expected " + std::to_string(n_columns) + " cells (as in the header), found " +
                               std::to_string(cells.size()) + ": the row ends before this column");
    if (cells.size() > n_columns)
      throw InputError::at(source, ln, "",
                           "expected " + std::to_string(n_columns) + " cells (as in the header), found " +
                               std::to_string(cells.size()) + ": cells after the last column '" +
                               layout.names.back() + "'");
    const auto name = [&](int c) { return layout.names[static_cast<std::size_t>(c)]; };
    const auto cell = [&](int c) { return cells[static_cast<std::size_t>(c)]; };
    Vec<Dim, Scalar> x;
    for (int a = 0; a < Dim; ++a)
      x[a] = number_cell<Scalar>(cell(layout.coord[a]), source, ln, name(layout.coord[a]), false);
    Scalar volume;
    if (layout.volume >= 0) {
      volume = number_cell<Scalar>(cell(layout.volume), source, ln, "volume", true);
    } else {
      const Scalar m = number_cell<Scalar>(cell(layout.mass), source, ln, "mass", true);
      const Scalar rho = number_cell<Scalar>(cell(layout.density), source, ln, "density", true);
      volume = m / rho;
      if (!(volume > Scalar(0)) || !std::isfinite(volume))
        throw InputError::at(source, ln, "mass",
                             "mass / density = " + std::string(cell(layout.mass)) + " / " + std::string(cell(layout.density)) +
                                 " is not a positive finite volume");
    }
    int side = 0;
    if (layout.side >= 0) {
      const auto v = parse_integer(cell(layout.side));
      if (!v || *v < INT_MIN || *v > INT_MAX)
        throw InputError::at(source, ln, "side",
                             "expected an integer side label, got '" + std::string(cell(layout.side)) + "'" +
                                 (v ? " (side labels are 32-bit integers)" : ""));
      side = static_cast<int>(*v);
    }
    set.positions.push_back(x);
    set.volumes.push_back(volume);
    set.sides.push_back(side);
    if (layout.h >= 0) set.h.push_back(number_cell<Scalar>(cell(layout.h), source, ln, "h", true));
    if (layout.kind >= 0) {
      const auto k = cell(layout.kind);
      if (k == "fluid" || k == "0") set.wall.push_back(0);
      else if (k == "wall" || k == "1") set.wall.push_back(1);
      else
        throw InputError::at(source, ln, "kind",
                             "expected fluid or wall (or 0 / 1), got '" + std::string(k.size() > 40 ? k.substr(0, 40) : k) + "'");
    }
    for (std::size_t f = 0; f < layout.field_columns.size(); ++f) {
      const int c = layout.field_columns[f];
      set.fields[f].push_back(number_cell<Scalar>(cell(c), source, ln, name(c), false));
    }
    line_of.push_back(ln);
  }
  // Coincident particles make r_ij = 0 for j != i: reject them, naming both lines.
  std::vector<std::size_t> order(set.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto less = [&](std::size_t a, std::size_t b) {
    for (int c = 0; c < Dim; ++c)
      if (set.positions[a][c] != set.positions[b][c]) return set.positions[a][c] < set.positions[b][c];
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t k = 1; k < order.size(); ++k)
    if (set.positions[order[k]] == set.positions[order[k - 1]]) {
      const auto first = std::min(order[k], order[k - 1]), second = std::max(order[k], order[k - 1]);
      throw InputError::at(source, line_of[second], "",
                           "particle at the same position as the particle on line " +
                               std::to_string(line_of[first]));
    }
  set.sides_given = layout.side >= 0;
  set.provenance.push_back("read from " + source);
  return set;
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> read_particle_csv(const std::string& path) {
  return parse_particle_csv<Dim, Scalar>(read_file(path), path);
}

template <int Dim, typename Scalar>
std::string format_particle_csv(const ParticleSet<Dim, Scalar>& particles) {
  std::string out;
  for (const auto& line : particles.provenance) out += "# " + line + "\n";
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < Dim; ++a) out += std::string(a ? "," : "") + axes[a];
  out += ",volume,side";
  const bool h = !particles.h.empty(), kind = !particles.wall.empty();
  if (h) out += ",h";
  if (kind) out += ",kind";
  for (const auto& name : particles.field_names) out += "," + name;
  out += "\n";
  for (std::size_t j = 0; j < particles.size(); ++j) {
    for (int a = 0; a < Dim; ++a)
      out += (a ? "," : "") + format_roundtrip(particles.positions[j][a]);
    out += "," + format_roundtrip(particles.volumes[j]) + "," + std::to_string(particles.sides[j]);
    if (h) out += "," + format_roundtrip(particles.h[j]);
    if (kind) out += particles.wall[j] ? ",wall" : ",fluid";
    for (const auto& column : particles.fields) out += "," + format_roundtrip(column[j]);
    out += "\n";
  }
  return out;
}

template ParticleSet<1, double> parse_particle_csv<1, double>(std::string_view, const std::string&);
template ParticleSet<2, double> parse_particle_csv<2, double>(std::string_view, const std::string&);
template ParticleSet<3, double> parse_particle_csv<3, double>(std::string_view, const std::string&);
template ParticleSet<1, long double> parse_particle_csv<1, long double>(std::string_view, const std::string&);
template ParticleSet<2, long double> parse_particle_csv<2, long double>(std::string_view, const std::string&);
template ParticleSet<3, long double> parse_particle_csv<3, long double>(std::string_view, const std::string&);
template ParticleSet<1, double> read_particle_csv<1, double>(const std::string&);
template ParticleSet<2, double> read_particle_csv<2, double>(const std::string&);
template ParticleSet<3, double> read_particle_csv<3, double>(const std::string&);
template ParticleSet<1, long double> read_particle_csv<1, long double>(const std::string&);
template ParticleSet<2, long double> read_particle_csv<2, long double>(const std::string&);
template ParticleSet<3, long double> read_particle_csv<3, long double>(const std::string&);
template std::string format_particle_csv<1, double>(const ParticleSet<1, double>&);
template std::string format_particle_csv<2, double>(const ParticleSet<2, double>&);
template std::string format_particle_csv<3, double>(const ParticleSet<3, double>&);
template std::string format_particle_csv<1, long double>(const ParticleSet<1, long double>&);
template std::string format_particle_csv<2, long double>(const ParticleSet<2, long double>&);
template std::string format_particle_csv<3, long double>(const ParticleSet<3, long double>&);

}  // namespace mfv
