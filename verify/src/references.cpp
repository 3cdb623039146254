#include "mfv/verify/references.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/verify/suite.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cfloat>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>

namespace mfv::verify {

namespace {

constexpr const char* kFormat = "mfverify-reference-1";

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

long double number_field(const nlohmann::json& j, const char* key, const std::string& path, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string())
    throw InputError(path + ": " + where + ": '" + key + "' must be a decimal string");
  const auto s = j[key].get<std::string>();
  if (s == "nan") return std::numeric_limits<long double>::quiet_NaN();
  if (s == "inf") return std::numeric_limits<long double>::infinity();
  const auto v = parse_number<long double>(s);
  if (!v) throw InputError(path + ": " + where + ": '" + key + "' is not a number: '" + s + "'");
  return *v;
}

std::string text_field(const nlohmann::json& j, const char* key, const std::string& path, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string()) throw InputError(path + ": " + where + ": missing string '" + key + "'");
  return j[key].get<std::string>();
}

}  // namespace

ReferenceFile make_reference_file(std::vector<ReferenceEntry> entries, const Suite& suite) {
  ReferenceFile f;
  f.suite = suite.name;
  f.long_double_digits = LDBL_MANT_DIG;
  f.long_double_wider_than_double = LDBL_MANT_DIG > DBL_MANT_DIG;
  f.epsilon = std::numeric_limits<long double>::epsilon();
  f.mfverify_version = MFV_VERSION;
  f.compiler = std::string("GCC ") + __VERSION__;
  f.date = utc_now();
  f.tolerance_policy = suite.tolerances.name + ": [reference] relative " + format_roundtrip(suite.tolerances.reference.relative) +
                       ", absolute " + format_roundtrip(suite.tolerances.reference.absolute) +
                       " (tol = cond eps (relative |value| + absolute (sum_j |phi_j|) max_j |f_j|))";
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  f.entries = std::move(entries);
  return f;
}

ReferenceFile read_reference_file(const std::string& path) {
  const std::string text = read_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(path + ": not a reference file (expected \"format\": \"" + kFormat + "\")");
  ReferenceFile f;
  const auto& p = j.at("provenance");
  f.suite = j.value("suite", "");
  f.precision = j.value("precision", "");
  f.long_double_digits = p.value("long_double_digits", 0);
  f.long_double_wider_than_double = p.value("long_double_wider_than_double", false);
  f.epsilon = number_field(p, "epsilon", path, "provenance");
  f.mfverify_version = p.value("mfverify_version", "");
  f.compiler = p.value("compiler", "");
  f.date = p.value("date", "");
  f.tolerance_policy = p.value("tolerance_policy", "");
  if (!j.contains("entries") || !j["entries"].is_array()) throw InputError(path + ": missing array 'entries'");
  std::size_t k = 0;
  for (const auto& e : j["entries"]) {
    const std::string where = "entry " + std::to_string(++k);
    ReferenceEntry r;
    r.id = text_field(e, "id", path, where);
    r.case_name = text_field(e, "case", path, where);
    r.kernel = text_field(e, "kernel", path, where);
    r.scheme = text_field(e, "scheme", path, where);
    r.output = text_field(e, "output", path, where);
    r.status = text_field(e, "status", path, where);
    if (!e.contains("particle") || !e["particle"].is_number_integer()) throw InputError(path + ": " + where + ": 'particle' must be an integer");
    r.particle = e["particle"].get<long>();
    r.h = number_field(e, "h", path, where);
    r.value = number_field(e, "value", path, where);
    r.tolerance = number_field(e, "tolerance", path, where);
    r.cond = number_field(e, "cond", path, where);
    f.entries.push_back(r);
  }
  return f;
}

void write_reference_file(const std::string& path, const ReferenceFile& f) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["suite"] = f.suite;
  j["precision"] = f.precision;
  j["provenance"] = {{"mfverify_version", f.mfverify_version},
                     {"compiler", f.compiler},
                     {"long_double_digits", f.long_double_digits},
                     {"long_double_wider_than_double", f.long_double_wider_than_double},
                     {"epsilon", format_roundtrip(f.epsilon)},
                     {"date", f.date},
                     {"tolerance_policy", f.tolerance_policy},
                     {"written_by", "mfverify bless (never edit by hand)"}};
  auto& entries = j["entries"] = nlohmann::ordered_json::array();
  for (const auto& e : f.entries)
    entries.push_back({{"id", e.id},
                       {"case", e.case_name},
                       {"kernel", e.kernel},
                       {"scheme", e.scheme},
                       {"h", format_roundtrip(e.h)},
                       {"particle", e.particle},
                       {"output", e.output},
                       {"status", e.status},
                       {"value", format_roundtrip(e.value)},
                       {"tolerance", format_significant(e.tolerance, 3)},
                       {"cond", format_significant(e.cond, 6)}});
  write_file_atomically(path, j.dump(1) + "\n");
}

std::string diff_reference_files(const std::optional<ReferenceFile>& old, const ReferenceFile& fresh, const std::string& path) {
  std::map<std::string, const ReferenceEntry*> before, after;
  if (old)
    for (const auto& e : old->entries) before[e.id] = &e;
  for (const auto& e : fresh.entries) after[e.id] = &e;
  std::string lines;
  std::size_t added = 0, removed = 0, changed = 0, same = 0;
  for (const auto& [id, e] : after) {
    const auto it = before.find(id);
    if (it == before.end()) {
      ++added;
      if (old) lines += fmt::format("  + {} = {}\n", id, format_roundtrip(e->value));
      continue;
    }
    const ReferenceEntry& o = *it->second;
    const bool equal = (o.status == e->status) &&
                       (o.value == e->value || (std::isnan(o.value) && std::isnan(e->value)));
    if (equal) {
      ++same;
      continue;
    }
    ++changed;
    const long double diff = std::fabs(e->value - o.value);
    lines += fmt::format("  ~ {}: {} -> {} (difference {}, {} tolerance {}{})\n", id, format_roundtrip(o.value),
                         format_roundtrip(e->value), format_significant(diff, 3),
                         diff > o.tolerance ? "ABOVE" : "within", format_significant(o.tolerance, 3),
                         o.status != e->status ? ", status " + o.status + " -> " + e->status : "");
  }
  for (const auto& [id, e] : before)
    if (!after.count(id)) {
      ++removed;
      lines += fmt::format("  - {} (was {})\n", id, format_roundtrip(e->value));
    }
  return fmt::format("{}: {}{} added, {} removed, {} changed, {} unchanged\n", path, old ? "" : "new file, ", added, removed,
                     changed, same) + lines;
}

}  // namespace mfv::verify
