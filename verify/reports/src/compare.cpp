#include "mfv/verify/reports/compare.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace mfv::verify {

namespace {

std::string ratio_text(double r) { return format_significant(r, 3); }

std::string degree_text(int d) { return d < 0 ? std::string("none") : std::to_string(d); }

}  // namespace

const char* to_string(Change::Kind k) {
  switch (k) {
    case Change::Kind::newly_failing: return "newly failing";
    case Change::Kind::degree_lowered: return "achieved degree lowered";
    case Change::Kind::drift: return "drift";
    case Change::Kind::order_moved: return "observed order moved";
    case Change::Kind::newly_passing: return "newly passing";
    case Change::Kind::degree_raised: return "achieved degree raised";
    case Change::Kind::added: return "added";
    case Change::Kind::removed: return "removed";
  }
  return "?";
}

ComparePolicy read_compare_policy(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse(read_file(path), path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  const auto* table = t["compare"].as_table();
  if (!table) throw InputError(path + ": no [compare] table");
  ComparePolicy p;
  p.source = path;
  for (const auto& [key, node] : *table) {
    const std::string k(key.str());
    const long line = static_cast<long>(node.source().begin.line);
    if (k == "rationale" || k == "measured") {
      if (!node.is_string()) throw InputError(fmt::format("{}:{}: key '{}': expected a string", path, line, k));
      continue;
    }
    double* target = k == "drift" ? &p.drift : k == "drift_floor" ? &p.drift_floor : k == "order_shift" ? &p.order_shift : nullptr;
    if (!target) throw InputError(fmt::format("{}:{}: unknown key '{}' (expected drift, drift_floor, order_shift, rationale, measured)", path, line, k));
    const auto v = node.value<double>();
    if (!v || !std::isfinite(*v) || !(*v > 0)) throw InputError(fmt::format("{}:{}: key '{}': expected a positive number", path, line, k));
    *target = *v;
  }
  if (!table->contains("rationale")) throw InputError(path + ": [compare] needs a rationale (why these numbers)");
  if (!(p.drift > 1)) throw InputError(fmt::format("{}: key 'drift': a factor above 1, got {}", path, p.drift));
  return p;
}

bool Comparison::worse() const {
  return std::any_of(changes.begin(), changes.end(), [](const Change& c) {
    return c.kind == Change::Kind::newly_failing || c.kind == Change::Kind::degree_lowered;
  });
}

bool Comparison::drifted() const {
  return std::any_of(changes.begin(), changes.end(),
                     [](const Change& c) { return c.kind == Change::Kind::drift || c.kind == Change::Kind::order_moved; });
}

Comparison compare_results(const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy) {
  if (base.suite != head.suite)
    throw InputError(fmt::format("{} is a run of suite '{}', {} of suite '{}': compare two runs of one suite", base.path, base.suite,
                                 head.path, head.suite));
  Comparison out;
  if (!base.suite_sha256.empty() && !head.suite_sha256.empty() && base.suite_sha256 != head.suite_sha256)
    out.notes.push_back("the suite file changed between the runs (sha256 " + base.suite_sha256.substr(0, 12) + " -> " +
                        head.suite_sha256.substr(0, 12) + ")");
  if (base.format < 3 || head.format < 3)
    out.notes.push_back(fmt::format("observed orders not compared: results format {} has none (format 3 does)",
                                    std::min(base.format, head.format)));
  std::map<std::string, const StoredCheck*> in_base;
  for (const auto& c : base.checks) in_base[c.id] = &c;
  std::set<std::string> in_head;
  const auto status_of = [](const StoredCheck& c) { return c.status == "skipped" && c.fails_the_run ? std::string("skipped (fails the run)") : c.status; };
  for (const auto& h : head.checks) {
    in_head.insert(h.id);
    const auto found = in_base.find(h.id);
    if (found == in_base.end()) {
      out.changes.push_back({Change::Kind::added, h.id, "", status_of(h)});
      if (h.failing()) out.changes.push_back({Change::Kind::newly_failing, h.id, "(absent)", status_of(h)});
      continue;
    }
    ++out.matched;
    const StoredCheck& b = *found->second;
    if (h.failing() && !b.failing()) out.changes.push_back({Change::Kind::newly_failing, h.id, status_of(b), status_of(h)});
    if (!h.failing() && b.failing() && h.status == "pass") out.changes.push_back({Change::Kind::newly_passing, h.id, status_of(b), status_of(h)});
    if (b.achieved && h.achieved && *b.achieved != *h.achieved && b.status != "skipped" && h.status != "skipped")
      out.changes.push_back({*h.achieved < *b.achieved ? Change::Kind::degree_lowered : Change::Kind::degree_raised, h.id,
                             degree_text(*b.achieved), degree_text(*h.achieved)});
    if (b.status == "pass" && h.status == "pass") {
      const double from = std::max(b.worst_ratio, policy.drift_floor), to = h.worst_ratio;
      if (to > policy.drift * from)
        out.changes.push_back({Change::Kind::drift, h.id, ratio_text(b.worst_ratio), fmt::format("{} ({}x)", ratio_text(to), ratio_text(to / from))});
    }
    if (b.observed_order && h.observed_order && std::isfinite(*b.observed_order) && std::isfinite(*h.observed_order) &&
        std::fabs(*h.observed_order - *b.observed_order) > policy.order_shift)
      out.changes.push_back({Change::Kind::order_moved, h.id, format_significant(*b.observed_order, 3), format_significant(*h.observed_order, 3)});
  }
  for (const auto& b : base.checks)
    if (!in_head.count(b.id)) out.changes.push_back({Change::Kind::removed, b.id, status_of(b), ""});
  std::stable_sort(out.changes.begin(), out.changes.end(), [](const Change& x, const Change& y) {
    return x.kind != y.kind ? x.kind < y.kind : x.id < y.id;
  });
  return out;
}

namespace {

constexpr Change::Kind kAllKinds[] = {Change::Kind::newly_failing, Change::Kind::degree_lowered, Change::Kind::drift,
                                      Change::Kind::order_moved,   Change::Kind::newly_passing,  Change::Kind::degree_raised,
                                      Change::Kind::added,         Change::Kind::removed};

std::size_t count_of(const Comparison& c, Change::Kind k) {
  return static_cast<std::size_t>(std::count_if(c.changes.begin(), c.changes.end(), [&](const Change& x) { return x.kind == k; }));
}

std::string verdict(const Comparison& c) {
  return c.worse() ? "WORSE" : c.drifted() ? "NOT WORSE (drift listed)" : c.changes.empty() ? "SAME" : "NOT WORSE";
}

std::string counts_line(const Comparison& c) {
  std::string s;
  for (const auto k : kAllKinds)
    if (const auto n = count_of(c, k)) s += fmt::format("{}{} {}", s.empty() ? "" : ", ", n, to_string(k));
  return s.empty() ? "no changes" : s;
}

}  // namespace

std::string comparison_summary(const Comparison& c) { return verdict(c) + " (" + counts_line(c) + ")"; }

std::string comparison_text(const Comparison& c, const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy) {
  std::string out = fmt::format("mfverify compare: suite '{}', {} checks in {}, {} in {}, {} matched\n", head.suite, base.checks.size(),
                                base.path, head.checks.size(), head.path, c.matched);
  out += fmt::format("drift: passing checks whose worst error / tolerance grew more than {}x (from at least {}); orders moved by more than {} ({})\n",
                     policy.drift, policy.drift_floor, policy.order_shift, policy.source.empty() ? "defaults" : policy.source);
  for (const auto& n : c.notes) out += "note: " + n + "\n";
  for (const auto k : kAllKinds) {
    if (!count_of(c, k)) continue;
    out += fmt::format("\n{} ({}):\n", to_string(k), count_of(c, k));
    for (const auto& x : c.changes)
      if (x.kind == k)
        out += x.base.empty() ? fmt::format("  {}: {}\n", x.id, x.head)
               : x.head.empty() ? fmt::format("  {}: {}\n", x.id, x.base)
                                : fmt::format("  {}: {} -> {}\n", x.id, x.base, x.head);
  }
  out += "\nCOMPARE: " + comparison_summary(c) + "\n";
  return out;
}

std::string comparison_markdown(const Comparison& c, const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy) {
  const auto cell = [](const std::string& s) {
    std::string o;
    for (const char ch : s) o += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return o;
  };
  std::string out = fmt::format("## MFVerify: {} — {}\n\n", verdict(c), counts_line(c));
  out += fmt::format("Suite `{}`: {} checks in the base, {} in the head, {} matched by id. Drift: a passing check's worst error / "
                     "tolerance grown more than {}x; orders moved by more than {}.\n",
                     head.suite, base.checks.size(), head.checks.size(), c.matched, policy.drift, policy.order_shift);
  for (const auto& n : c.notes) out += "\n> " + n + "\n";
  constexpr std::size_t kRows = 200;  // per kind; a summary, not a dump
  for (const auto k : kAllKinds) {
    const auto n = count_of(c, k);
    if (!n) continue;
    out += fmt::format("\n### {} ({})\n\n| check | base | head |\n|---|---|---|\n", to_string(k), n);
    std::size_t shown = 0;
    for (const auto& x : c.changes)
      if (x.kind == k && shown++ < kRows) out += fmt::format("| `{}` | {} | {} |\n", cell(x.id), cell(x.base), cell(x.head));
    if (n > kRows) out += fmt::format("\n... and {} more (the console report lists every one)\n", n - kRows);
  }
  return out;
}

}  // namespace mfv::verify
