#include "mfv/particle_files/vtk.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <pugixml.hpp>
#include <zlib.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>

namespace mfv {

namespace {

struct Format {
  std::string source;
  bool big_endian = false;
  int header_bytes = 4;  // UInt32 or UInt64
  bool zlib = false;
  std::string appended;  // the bytes after AppendedData's '_' (raw), or its base64 text
  bool appended_base64 = false;
  std::vector<std::size_t> appended_offsets;  // every array's offset into `appended`, sorted
};

[[noreturn]] void fail(const Format& f, const std::string& what) { throw InputError(f.source + ": " + what); }

/// Base64 decoding that accepts padding inside the text: each '='-padded group ends a segment
/// and the next starts afresh, so the header and the data encoded apart (as VTK does) decode to
/// the same bytes as encoded together (as meshio does). Whitespace is skipped.
std::optional<std::string> base64_decode(std::string_view text) {
  static const auto table = [] {
    std::array<int, 256> t{};
    t.fill(-1);
    const char* chars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(chars[i])] = i;
    return t;
  }();
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned quad[4];
  int have = 0, pad = 0;
  for (const char ch : text) {
    if (ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t') continue;
    if (ch == '=') {
      if (have < 2) return std::nullopt;
      quad[have++] = 0;
      ++pad;
    } else {
      if (pad > 0) return std::nullopt;  // data after padding within a group
      const int v = table[static_cast<unsigned char>(ch)];
      if (v < 0) return std::nullopt;
      quad[have++] = static_cast<unsigned>(v);
    }
    if (have == 4) {
      const unsigned bits = quad[0] << 18 | quad[1] << 12 | quad[2] << 6 | quad[3];
      out.push_back(static_cast<char>(bits >> 16 & 0xff));
      if (pad < 2) out.push_back(static_cast<char>(bits >> 8 & 0xff));
      if (pad < 1) out.push_back(static_cast<char>(bits & 0xff));
      have = pad = 0;
    }
  }
  if (have != 0) return std::nullopt;
  return out;
}

std::string base64_encode(std::string_view bytes) {
  const char* chars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned bits = 0;
    for (std::size_t k = 0; k < 3; ++k) bits = bits << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    out.push_back(chars[bits >> 18 & 63]);
    out.push_back(chars[bits >> 12 & 63]);
    out.push_back(n > 1 ? chars[bits >> 6 & 63] : '=');
    out.push_back(n > 2 ? chars[bits & 63] : '=');
  }
  return out;
}

/// An unsigned integer of `bytes` bytes at p, in the file's byte order.
std::uint64_t read_uint(const char* p, int bytes, bool big_endian) {
  std::uint64_t v = 0;
  for (int k = 0; k < bytes; ++k) {
    const auto byte = static_cast<unsigned char>(p[big_endian ? k : bytes - 1 - k]);
    v = v << 8 | byte;
  }
  return v;
}

struct Type {
  int bytes = 0;
  bool is_float = false, is_signed = false;
};

std::optional<Type> type_of(const std::string& name) {
  static const std::map<std::string, Type> types{
      {"Int8", {1, false, true}},    {"UInt8", {1, false, false}},  {"Int16", {2, false, true}}, {"UInt16", {2, false, false}},
      {"Int32", {4, false, true}},   {"UInt32", {4, false, false}}, {"Int64", {8, false, true}}, {"UInt64", {8, false, false}},
      {"Float32", {4, true, true}},  {"Float64", {8, true, true}}};
  const auto it = types.find(name);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

/// The values of `count` items of type t at p (the file's byte order).
std::vector<long double> values_of(const char* p, std::size_t count, const Type& t, bool big_endian) {
  std::vector<long double> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint64_t u = read_uint(p + i * static_cast<std::size_t>(t.bytes), t.bytes, big_endian);
    if (t.is_float && t.bytes == 4) {
      out[i] = std::bit_cast<float>(static_cast<std::uint32_t>(u));
    } else if (t.is_float) {
      out[i] = std::bit_cast<double>(u);
    } else if (t.is_signed) {
      const int shift = 64 - 8 * t.bytes;
      out[i] = static_cast<long double>(static_cast<std::int64_t>(u << shift) >> shift);
    } else {
      out[i] = static_cast<long double>(u);
    }
  }
  return out;
}

/// The data bytes of a binary block (header, then the data or its zlib blocks), given the block
/// from its start (`bytes` may run on past its end).
std::string block_data(const Format& f, std::string_view bytes, const std::string& what) {
  const auto hb = static_cast<std::size_t>(f.header_bytes);
  const auto need = [&](std::size_t n) {
    if (bytes.size() < n) fail(f, fmt::format("{}: the block is truncated ({} bytes, its header asks for {})", what, bytes.size(), n));
  };
  need(hb);
  if (!f.zlib) {
    const std::uint64_t n = read_uint(bytes.data(), f.header_bytes, f.big_endian);
    need(hb + n);
    return std::string(bytes.substr(hb, n));
  }
  need(3 * hb);
  const std::uint64_t blocks = read_uint(bytes.data(), f.header_bytes, f.big_endian);
  const std::uint64_t block_size = read_uint(bytes.data() + hb, f.header_bytes, f.big_endian);
  const std::uint64_t last = read_uint(bytes.data() + 2 * hb, f.header_bytes, f.big_endian);
  if (blocks > bytes.size() / hb) fail(f, fmt::format("{}: a compressed header of {} blocks is longer than the data", what, blocks));
  need((3 + blocks) * hb);
  if (blocks > 0 && (block_size == 0 || last > block_size))
    fail(f, fmt::format("{}: compressed header: block size {}, last block {}", what, block_size, last));
  std::string out;
  std::size_t at = (3 + blocks) * hb;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t csize = read_uint(bytes.data() + (3 + b) * hb, f.header_bytes, f.big_endian);
    need(at + csize);
    const std::uint64_t size = b + 1 == blocks && last != 0 ? last : block_size;
    // zlib inflates at most 1032 bytes per byte of input: a larger claim is a damaged header (and
    // would otherwise be allocated before inflating).
    if (size > 1032 * csize + 64) fail(f, fmt::format("{}: compressed block {} of {} bytes claims {} bytes inflated", what, b, csize, size));
    std::string plain(size, '\0');
    uLongf got = static_cast<uLongf>(size);
    const int rc = uncompress(reinterpret_cast<Bytef*>(plain.data()), &got, reinterpret_cast<const Bytef*>(bytes.data() + at),
                              static_cast<uLong>(csize));
    if (rc != Z_OK || got != size)
      fail(f, fmt::format("{}: compressed block {} does not inflate to its {} bytes (zlib: {})", what, b, size,
                          rc == Z_OK ? "short" : rc == Z_DATA_ERROR ? "corrupt data" : rc == Z_BUF_ERROR ? "more data" : "error"));
    out += plain;
    at += csize;
  }
  return out;
}

/// An array's values: `count` items of its type, in its format.
std::vector<long double> read_array(const Format& f, const pugi::xml_node& a, std::size_t count, const std::string& what) {
  const std::string type_name = a.attribute("type").as_string();
  const auto type = type_of(type_name);
  if (!type)
    fail(f, fmt::format("{}: type '{}' is not a numeric type (Int8 ... UInt64, Float32, Float64)", what, type_name.empty() ? "(none)" : type_name));
  const std::string format = a.attribute("format") ? a.attribute("format").as_string() : "ascii";
  if (format == "ascii") {
    std::vector<long double> out;
    std::string_view text = a.child_value();
    std::size_t k = 0;
    while (true) {
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k == text.size()) break;
      std::size_t e = k;
      while (e < text.size() && !std::isspace(static_cast<unsigned char>(text[e]))) ++e;
      const std::string_view token = text.substr(k, e - k);
      std::optional<long double> v;
      if (type->is_float) {
        // At the array's own precision: the decimal a writer printed for its float or double
        // reads back to that value (VTK prints the shortest round-trip digits).
        if (type->bytes == 4) {
          if (const auto x = parse_number<float>(token)) v = *x;
        } else if (const auto x = parse_number<double>(token)) {
          v = *x;
        }
        if (!v && (token == "nan" || token == "NaN" || token == "-nan")) v = std::numeric_limits<long double>::quiet_NaN();
        if (!v && (token == "inf" || token == "-inf" || token == "Infinity" || token == "-Infinity"))
          v = token[0] == '-' ? -std::numeric_limits<long double>::infinity() : std::numeric_limits<long double>::infinity();
      } else if (const auto i = parse_integer(token)) {
        v = static_cast<long double>(*i);
      }
      if (!v)
        fail(f, fmt::format("{}: value {} '{}' is not a number of type {}", what, out.size(), token.size() > 40 ? token.substr(0, 40) : token,
                            type_name));
      out.push_back(*v);
      k = e;
    }
    if (out.size() != count) fail(f, fmt::format("{}: {} values, expected {}", what, out.size(), count));
    return out;
  }
  std::string data;
  if (format == "binary") {
    const auto bytes = base64_decode(a.child_value());
    if (!bytes) fail(f, what + ": its text is not base64 (format=\"binary\")");
    data = block_data(f, *bytes, what);
  } else if (format == "appended") {
    if (!a.attribute("offset")) fail(f, what + ": format=\"appended\" without an offset");
    const auto offset = parse_integer(a.attribute("offset").as_string());
    if (!offset || *offset < 0 || static_cast<std::size_t>(*offset) > f.appended.size())
      fail(f, fmt::format("{}: offset '{}' is not within the AppendedData ({} bytes)", what, a.attribute("offset").as_string(),
                          f.appended.size()));
    const auto at = static_cast<std::size_t>(*offset);
    if (f.appended_base64) {
      const auto next = std::upper_bound(f.appended_offsets.begin(), f.appended_offsets.end(), at);
      const std::size_t end = next == f.appended_offsets.end() ? f.appended.size() : *next;
      const auto bytes = base64_decode(std::string_view(f.appended).substr(at, end - at));
      if (!bytes) fail(f, what + ": its appended data is not base64 (AppendedData encoding=\"base64\")");
      data = block_data(f, *bytes, what);
    } else {
      data = block_data(f, std::string_view(f.appended).substr(at), what);
    }
  } else {
    fail(f, fmt::format("{}: format '{}' is not ascii, binary or appended", what, format));
  }
  const auto item = static_cast<std::size_t>(type->bytes);
  if (data.size() != count * item)
    fail(f, fmt::format("{}: {} bytes of {}, expected {} values ({} bytes)", what, data.size(), type_name, count, count * item));
  return values_of(data.data(), count, *type, f.big_endian);
}

/// Separates a raw AppendedData section (binary bytes the XML parser must not see) from the XML.
std::string split_appended(std::string_view bytes, Format& f) {
  const std::size_t tag = bytes.find("<AppendedData");
  if (tag == std::string_view::npos) return std::string(bytes);
  const std::size_t close = bytes.find('>', tag);
  const std::size_t underscore = close == std::string_view::npos ? close : bytes.find('_', close);
  const std::size_t end = bytes.rfind("</AppendedData>");
  if (close == std::string_view::npos || underscore == std::string_view::npos || end == std::string_view::npos || end < underscore)
    fail(f, "AppendedData: no '_' opening the data or no </AppendedData> closing it (truncated?)");
  const std::string_view head = bytes.substr(tag, close - tag);
  f.appended_base64 = head.find("\"base64\"") != std::string_view::npos;
  if (!f.appended_base64 && head.find("\"raw\"") == std::string_view::npos)
    fail(f, "AppendedData: encoding is not raw or base64");
  f.appended = std::string(bytes.substr(underscore + 1, end - underscore - 1));
  if (f.appended_base64) {  // the text up to the closing tag, without its trailing whitespace
    while (!f.appended.empty() && std::isspace(static_cast<unsigned char>(f.appended.back()))) f.appended.pop_back();
  }
  return std::string(bytes.substr(0, underscore + 1)) + std::string(bytes.substr(end));
}

/// Adds a column, or extends the column of that name (a later piece).
void append_column(ParticleColumns& c, const std::string& name, std::vector<long double> values, const std::string& where, bool integer) {
  for (auto& col : c.columns)
    if (col.name == name) {
      col.values.insert(col.values.end(), values.begin(), values.end());
      return;
    }
  c.columns.push_back(Column{name, std::move(values), where, integer});
}

}  // namespace

ParticleColumns parse_vtk_xml(std::string_view bytes, const std::string& source) {
  Format f;
  f.source = source;
  const std::string xml = split_appended(bytes, f);
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) fail(f, fmt::format("not a VTK XML file: XML error at byte {}: {}", parsed.offset, parsed.description()));
  const pugi::xml_node root = doc.child("VTKFile");
  if (!root) fail(f, "not a VTK XML file: no <VTKFile> element");
  const std::string type = root.attribute("type").as_string();
  if (type != "UnstructuredGrid" && type != "PolyData")
    fail(f, fmt::format("VTKFile type '{}': particles are read from UnstructuredGrid (.vtu) or PolyData (.vtp)", type));
  const std::string order = root.attribute("byte_order") ? root.attribute("byte_order").as_string() : "LittleEndian";
  if (order != "LittleEndian" && order != "BigEndian") fail(f, "byte_order '" + order + "' is not LittleEndian or BigEndian");
  f.big_endian = order == "BigEndian";
  const std::string header = root.attribute("header_type") ? root.attribute("header_type").as_string() : "UInt32";
  if (header != "UInt32" && header != "UInt64") fail(f, "header_type '" + header + "' is not UInt32 or UInt64");
  f.header_bytes = header == "UInt64" ? 8 : 4;
  if (root.attribute("compressor")) {
    const std::string compressor = root.attribute("compressor").as_string();
    if (compressor != "vtkZLibDataCompressor")
      fail(f, "compressor '" + compressor + "' is not read (vtkZLibDataCompressor is; write the file with zlib or none)");
    f.zlib = true;
  }
  const pugi::xml_node grid = root.child(type.c_str());
  if (!grid) fail(f, "no <" + type + "> element in <VTKFile>");
  for (const auto& a : grid.select_nodes(".//DataArray[@format='appended']")) {
    const auto offset = parse_integer(a.node().attribute("offset").as_string());
    if (offset && *offset >= 0) f.appended_offsets.push_back(static_cast<std::size_t>(*offset));
  }
  std::sort(f.appended_offsets.begin(), f.appended_offsets.end());
  ParticleColumns c;
  c.source = source;
  int piece_no = 0;
  std::optional<std::set<std::string>> names_of_first;
  for (const pugi::xml_node piece : grid.children("Piece")) {
    const std::string p = fmt::format("piece {}", piece_no++);
    const auto n_points = parse_integer(piece.attribute("NumberOfPoints").as_string());
    if (!n_points || *n_points < 0) fail(f, p + ": NumberOfPoints '" + piece.attribute("NumberOfPoints").as_string() + "' is not a count");
    const auto n = static_cast<std::size_t>(*n_points);
    const pugi::xml_node points = piece.child("Points").child("DataArray");
    if (!points) fail(f, p + ": no <Points> array (the particles' positions)");
    const long comps = points.attribute("NumberOfComponents") ? points.attribute("NumberOfComponents").as_int() : 1;
    if (comps != 3) fail(f, fmt::format("{}: Points have {} components, VTK's have 3", p, comps));
    if (n > (std::size_t{1} << 40)) fail(f, p + ": NumberOfPoints is too large");
    const auto xyz = read_array(f, points, 3 * n, p + ": Points");
    std::set<std::string> names;
    for (int a = 0; a < 3; ++a) {
      std::vector<long double> axis(n);
      for (std::size_t i = 0; i < n; ++i) axis[i] = xyz[3 * i + static_cast<std::size_t>(a)];
      const char* name[3] = {"x", "y", "z"};
      append_column(c, name[a], std::move(axis), "Points", false);
      names.insert(name[a]);
    }
    for (const pugi::xml_node a : piece.child("PointData").children("DataArray")) {
      const std::string name = a.attribute("Name").as_string();
      const std::string what = fmt::format("{}: array '{}'", p, name);
      if (name.empty()) fail(f, p + ": a point-data array without a Name");
      const long k = a.attribute("NumberOfComponents") ? a.attribute("NumberOfComponents").as_int() : 1;
      if (k < 1 || k > 3) fail(f, fmt::format("{}: {} components (1, 2 or 3 are read: a scalar, or NAME_x, NAME_y [, NAME_z])", what, k));
      const auto values = read_array(f, a, static_cast<std::size_t>(k) * n, what);
      const auto t = type_of(a.attribute("type").as_string());
      for (long comp = 0; comp < k; ++comp) {
        const std::string column = k == 1 ? name : name + "_" + "xyz"[comp];
        std::vector<long double> v(n);
        for (std::size_t i = 0; i < n; ++i) v[i] = values[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(comp)];
        if (!names.insert(column).second) fail(f, fmt::format("{}: a second column '{}'", what, column));
        append_column(c, column, std::move(v), "array '" + name + "'", !t->is_float);
      }
    }
    if (names_of_first && *names_of_first != names)
      fail(f, p + ": its point-data arrays differ from piece 0's (every piece must carry the same arrays)");
    names_of_first = names;
  }
  if (piece_no == 0) fail(f, "no <Piece> in <" + type + ">");
  drop_zero_axes(c);
  return c;
}

namespace {

/// One array as base64 binary with zlib compression (a single block) and a UInt64 header.
std::string compressed_block(const std::string& data) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(data.data()),
                static_cast<uLong>(data.size()), Z_DEFAULT_COMPRESSION) != Z_OK)
    throw std::runtime_error("zlib: compress2 failed");
  packed.resize(size);
  const auto u64 = [](std::uint64_t v) {
    std::string s(8, '\0');
    std::memcpy(s.data(), &v, 8);
    return s;
  };
  const std::uint64_t blocks = data.empty() ? 0 : 1;
  std::string header = u64(blocks) + u64(data.size()) + u64(data.size());
  if (blocks) header += u64(packed.size());
  return base64_encode(header) + base64_encode(blocks ? packed : std::string());
}

template <typename T>
std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

std::string data_array(const std::string& type, const std::string& name, int components, const std::string& data) {
  std::string out = "<DataArray type=\"" + type + "\"";
  if (!name.empty()) out += " Name=\"" + name + "\"";
  if (components != 1) out += " NumberOfComponents=\"" + std::to_string(components) + "\"";
  return out + " format=\"binary\">" + compressed_block(data) + "</DataArray>\n";
}

}  // namespace

std::string format_vtk_xml(const ParticleColumns& c, bool polydata) {
  static_assert(std::endian::native == std::endian::little, "the writer writes the host's bytes as LittleEndian");
  const std::size_t n = c.size();
  std::vector<double> xyz(3 * n, 0.0);
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    if (const Column* col = c.find(axes[a]))
      for (std::size_t i = 0; i < n; ++i) xyz[3 * i + static_cast<std::size_t>(a)] = static_cast<double>(col->values[i]);
  std::string point_data;
  for (const auto& col : c.columns) {
    if (col.name == "x" || col.name == "y" || col.name == "z") continue;
    if (col.integer) {
      std::vector<std::int64_t> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::int64_t>(col.values[i]);
      point_data += data_array("Int64", col.name, 1, bytes_of(v));
    } else {
      std::vector<double> v(n);
      for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>(col.values[i]);
      point_data += data_array("Float64", col.name, 1, bytes_of(v));
    }
  }
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  const std::string type = polydata ? "PolyData" : "UnstructuredGrid";
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + type +
                    "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n<" +
                    type + ">\n";
  out += polydata ? fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n, n)
                  : fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  out += "<PointData>\n" + point_data + "</PointData>\n<Points>\n" + data_array("Float64", "Points", 3, bytes_of(xyz)) + "</Points>\n";
  if (polydata) {
    out += "<Verts>\n" + data_array("Int64", "connectivity", 1, bytes_of(connectivity)) +
           data_array("Int64", "offsets", 1, bytes_of(offsets)) + "</Verts>\n";
  } else {
    const std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
    out += "<Cells>\n" + data_array("Int64", "connectivity", 1, bytes_of(connectivity)) +
           data_array("Int64", "offsets", 1, bytes_of(offsets)) + data_array("UInt8", "types", 1, bytes_of(types)) + "</Cells>\n";
  }
  return out + "</Piece>\n</" + type + ">\n</VTKFile>\n";
}

}  // namespace mfv
