#include "mfv/verify/reports/results.hpp"

#include "mfv/verify/reports/markdown_html.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/sha256.hpp"
#include "mfv/verify/cases/classes.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sys/utsname.h>

#include <optional>
#include <set>
#include <thread>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

namespace mfv::verify {

namespace {

/// Order of a derivative name: value 0, d_x 1, d_xy 2, ...
int derivative_order(const std::string& name) { return name == "value" ? 0 : static_cast<int>(name.size()) - 2; }

/// The operator a result's output belongs to: "lap", "div" or "curl" for an operator's column
/// (curl_x, curl_y, curl_z are the curl's), empty for a derivative.
std::string operator_of(const std::string& output) {
  if (output == "lap" || output == "div" || output == "curl") return output;
  if (output.rfind("curl_", 0) == 0) return "curl";
  return {};
}

std::string degree_text(int d) { return d < 0 ? "-" : std::to_string(d); }

struct Cell {
  std::map<int, int> min_achieved, claim;  // per derivative order
  std::map<int, bool> failed, better_all;
  bool present = false;
};


/// The reproduction matrix: per (scheme, dimension) and class, the lowest achieved degree per
/// derivative order over kernels and derivatives, marked '+' (better than claimed) or '!' (fails);
/// then a table with a row per (scheme, dimension, operator) for the operators' columns (lap,
/// div, curl).
std::string reproduction_matrix(const RunResult& r) {
  std::string out;
  using Row = std::tuple<std::string, int, std::string>;  // scheme, dimension, operator (empty: derivatives)
  std::map<Row, std::map<std::string, Cell>> matrix;
  std::vector<Row> order;
  for (const auto& c : r.checks) {
    if (c.type != "reproduction" || c.status == CheckStatus::skipped || c.particle_class.empty()) continue;
    const std::string op = operator_of(c.derivative);
    const Row key{c.scheme, c.dimension, op};
    if (!matrix.count(key)) order.push_back(key);
    Cell& cell = matrix[key][c.particle_class];
    cell.present = true;
    const int o = op.empty() ? derivative_order(c.derivative) : 0;
    if (!cell.min_achieved.count(o)) {
      cell.min_achieved[o] = c.achieved;
      cell.claim[o] = c.claimed;
      cell.better_all[o] = true;
    }
    cell.min_achieved[o] = std::min(cell.min_achieved[o], c.achieved);
    cell.claim[o] = std::min(cell.claim[o], c.claimed);
    cell.failed[o] = cell.failed[o] || c.status != CheckStatus::pass;
    cell.better_all[o] = cell.better_all[o] && c.better;
  }
  // Conservation (sum_i V_i G_i = 0) per (scheme, dimension), when the run judged it: "yes"
  // where every case holds, "no" where one does not, "!" appended where claimed and failing. A
  // scheme that claims it somewhere is judged on the cases it claims it on: the others are those
  // with an asymmetric pair kernel (per-particle h, gather or scatter), where no pair form can.
  std::map<std::pair<std::string, int>, std::string> conservative;
  std::set<std::pair<std::string, int>> claims_somewhere;
  for (const auto& c : r.checks)
    if (c.type == "conservation" && c.claimed == 1) claims_somewhere.insert({c.scheme, c.dimension});
  for (const auto& c : r.checks) {
    if (c.type != "conservation" || c.status == CheckStatus::skipped || c.status == CheckStatus::error) continue;
    if (c.claimed == 0 && claims_somewhere.count({c.scheme, c.dimension})) continue;
    auto& text = conservative[{c.scheme, c.dimension}];
    if (text.empty()) text = "yes";
    if (c.achieved == 0) text = "no";
    if (c.status == CheckStatus::fail) text = "no!";
  }
  // The derivatives' rows, then the operators' (a table of their own).
  for (const bool operators : {false, true}) {
    std::vector<Row> rows;
    for (const auto& key : order)
      if (std::get<2>(key).empty() != operators) rows.push_back(key);
    if (rows.empty()) continue;
    out += operators ? "\nreproduction of the operators (vector monomials): achieved degree of each column, lowest over kernels\n"
                       "and the operator's columns (curl: curl_x, curl_y, curl_z in 3D)\n"
                     : "\nreproduction: achieved polynomial degree per derivative order (value/first/second/...), lowest over\n"
                       "kernels and derivatives; '+' better than claimed, '!' below the claim (fails), '-' none, '.' class absent\n";
    const auto classes = table_classes(std::any_of(r.checks.begin(), r.checks.end(),
                                                   [](const CheckResult& c) { return c.particle_class == "near-wall"; }));
    const bool with_conservation = !operators && !conservative.empty();
    if (with_conservation)
      out += "conservative: sum_i V_i G_i = 0 on every case judged, or where claimed on every case claimed ('!' claimed and\n"
             "failing, '.' not judged)\n";
    out += fmt::format("{:<24} {:>3}", operators ? "scheme, operator" : "scheme", "dim");
    for (const auto cls : classes) out += fmt::format(" {:>19}", to_string(cls));
    if (with_conservation) out += fmt::format(" {:>13}", "conservative");
    out += "\n";
    for (const auto& key : rows) {
      const auto& [scheme, dim, op] = key;
      out += fmt::format("{:<24} {:>2}D", op.empty() ? scheme : scheme + " " + op, dim);
      for (const auto cls : classes) {
        const auto it = matrix[key].find(to_string(cls));
        std::string text = ".";
        if (it != matrix[key].end()) {
          text.clear();
          for (const auto& [o, a] : it->second.min_achieved) {
            if (!text.empty()) text += "/";
            text += degree_text(a);
            if (it->second.failed[o]) text += "!";
            else if (it->second.better_all[o]) text += "+";
          }
        }
        out += fmt::format(" {:>19}", text);
      }
      if (with_conservation) {
        const auto it = conservative.find({scheme, dim});
        out += fmt::format(" {:>13}", it == conservative.end() ? "." : it->second);
      }
      out += "\n";
    }
  }
  return out;
}

/// "N checks: p pass, f fail, e error[, s skipped]" of a list of checks.
std::string count_text(const std::vector<const CheckResult*>& checks) {
  std::array<std::size_t, 4> n{};
  for (const auto* c : checks) ++n[static_cast<std::size_t>(c->status)];
  return fmt::format("{:>6} {}: {} pass, {} fail, {} error{}", checks.size(), checks.size() == 1 ? "check" : "checks", n[0], n[1], n[2],
                     n[3] ? fmt::format(", {} skipped", n[3]) : std::string());
}

/// One line per check type (counts by status); with a user's scheme in the run, the counts of
/// the user's schemes and of the library's self-checks apart; the canaries' verdicts.
std::string type_counts(const RunResult& r) {
  std::string out;
  std::map<std::string, std::vector<const CheckResult*>> by_type;
  std::vector<const CheckResult*> user, library;
  std::set<std::string> user_schemes;
  for (const auto& c : r.checks) {
    by_type[c.type].push_back(&c);
    (c.user ? user : library).push_back(&c);
    if (c.user) user_schemes.insert(c.scheme);
  }
  out += "\n";
  std::size_t width = 13;
  for (const auto& entry : by_type) width = std::max(width, entry.first.size());
  for (const auto& [type, list] : by_type) out += fmt::format("{:<{}} {}\n", type, width, count_text(list));
  if (!user.empty()) {
    std::string names;
    for (const auto& n : user_schemes) names += (names.empty() ? "" : ", ") + n;
    out += fmt::format("your schemes ({}): {}\n", names, trim(count_text(user)));
    if (!library.empty())
      out += fmt::format("library self-checks (built-in schemes, kernels, published values, canaries): {}\n", trim(count_text(library)));
  }
  for (const auto& c : r.checks)
    if (c.type == "canary") out += fmt::format("canary {}: {}\n", c.scheme, c.status == CheckStatus::pass ? "caught" : c.message);
  return out;
}

/// The skipped checks, grouped by reason (which names the scheme) with the check types it
/// concerns; which of them fail the run.
std::string skipped_section(const RunResult& r) {
  struct Group {
    std::map<std::string, std::size_t> types;
    std::set<std::string> schemes;
    std::size_t n = 0;
    bool fails = false;
  };
  std::map<std::pair<std::string, std::string>, Group> groups;  // (kind, reason)
  std::size_t n = 0, failing = 0;
  for (const auto& c : r.checks) {
    if (c.status != CheckStatus::skipped) continue;
    ++n;
    const bool fails = r.fails_the_run(c);
    failing += fails;
    auto& g = groups[{to_string(c.skip), c.message}];
    ++g.types[c.type];
    if (!c.scheme.empty()) g.schemes.insert(c.scheme);
    ++g.n;
    g.fails = g.fails || fails;
  }
  if (n == 0) return {};
  std::string out = fmt::format("\nSKIPPED ({} {} not run{}):\n", n, n == 1 ? "check" : "checks",
                                failing ? fmt::format("; {} of them fail the run: the suite names their schemes and "
                                                      "--skipped fail is the policy",
                                                      failing)
                                        : std::string());
  for (const auto& [key, g] : groups) {
    std::string types;
    for (const auto& [type, count] : g.types) types += fmt::format("{}{} {}", types.empty() ? "" : ", ", type, count);
    // A reason that does not name its schemes (an operator a scheme does not offer) lists them.
    std::string schemes;
    const std::string& reason = key.second;  // (a structured binding cannot be captured before C++20's clang 16)
    if (std::none_of(g.schemes.begin(), g.schemes.end(), [&](const std::string& name) { return reason.find(name) != std::string::npos; }))
      for (const auto& name : g.schemes) schemes += (schemes.empty() ? " (" : ", ") + name;
    if (!schemes.empty()) schemes += ")";
    out += fmt::format("  {}{} {} ({}), {}: {}{}\n", g.fails ? "FAIL " : "", g.n, g.n == 1 ? "check" : "checks", types, key.first,
                       key.second, schemes);
  }
  return out;
}

/// Singular and ill-conditioned particles never get a value and are left out of the check that
/// meets them; the report says how many, so that a check passing on few particles shows.
std::string not_evaluated_line(const RunResult& r) {
  std::string out;
  std::size_t evaluations = 0, missing = 0, checks_with = 0;
  const CheckResult* worst = nullptr;
  for (const auto& c : r.checks) {
    if (c.type != "reproduction" && c.type != "moments" && c.type != "same-as") continue;
    evaluations += c.n_particles;
    if (c.n_not_evaluated == 0) continue;
    missing += c.n_not_evaluated;
    ++checks_with;
    if (!worst || c.n_not_evaluated * worst->n_particles > worst->n_not_evaluated * c.n_particles) worst = &c;
  }
  if (evaluations > 0 && missing == 0)
    out += fmt::format("not evaluated: none of {} particle evaluations (singular or ill-conditioned systems; no fallbacks in runs)\n",
                       evaluations);
  else if (missing > 0)
    out += fmt::format("not evaluated: {} of {} particle evaluations in {} checks were singular or ill-conditioned (no value, "
                       "left out of their check; no fallbacks in runs); largest share: {} ({} of {})\n",
                       missing, evaluations, checks_with, worst->id, worst->n_not_evaluated, worst->n_particles);
  return out;
}

/// The failures and errors: grouped first (what broke, where), then the individual checks,
/// errors before failures (at most 40).
std::string failures_section(const RunResult& r) {
  const std::size_t n_fail = r.count(CheckStatus::fail), n_error = r.count(CheckStatus::error);
  if (n_fail + n_error == 0) return {};
  std::string out;
  // Grouped first (what broke, where), then the individual checks, errors before failures.
  std::map<std::string, std::pair<std::set<std::string>, std::size_t>> groups;
  for (const auto& c : r.checks) {
    if (c.status != CheckStatus::fail && c.status != CheckStatus::error) continue;
    std::string key = c.type;
    if (!c.scheme.empty()) key += " " + c.scheme;
    if (c.dimension) key += " " + std::to_string(c.dimension) + "D";
    auto& g = groups[key];
    if (!c.particle_class.empty()) g.first.insert(c.particle_class);
    ++g.second;
  }
  out += fmt::format("\nFAILURES ({} failed, {} errors), by check type, scheme and dimension:\n", n_fail, n_error);
  for (const auto& [key, g] : groups) {
    std::string classes;
    for (const auto& cls : g.first) classes += (classes.empty() ? "" : ", ") + cls;
    out += fmt::format("  {:<36} {:>5} checks{}\n", key, g.second, classes.empty() ? "" : " (" + classes + ")");
  }
  out += "\n";
  std::size_t shown = 0;
  for (const CheckStatus want : {CheckStatus::error, CheckStatus::fail})
    for (const auto& c : r.checks) {
      if (c.status != want) continue;
      if (++shown > 40) break;
      out += fmt::format("  {} {}: {}\n", c.status == CheckStatus::error ? "ERROR" : "FAIL", c.id, c.message);
    }
  if (shown > 40) out += fmt::format("  ... and {} more (see --json)\n", n_fail + n_error - 40);
  return out;
}

}  // namespace

std::string display_path(const std::string& p) {
  std::error_code ec;
  const auto rel = std::filesystem::path(p).lexically_relative(std::filesystem::current_path(ec));
  const std::string r = rel.string();
  return ec || r.empty() || r.rfind("..", 0) == 0 ? p : r;
}

std::string console_summary(const RunResult& r, bool with_time) {
  std::string out = fmt::format("mfverify run: suite '{}' ({}), tolerances {}\n", r.suite_name, display_path(r.suite_path),
                                display_path(r.tolerance_source));
  out += reproduction_matrix(r);
  out += type_counts(r);
  out += not_evaluated_line(r);
  if (!r.seeds.empty()) {
    // Random particle sets are reproducible from these (convergence levels use seed + level).
    std::string list;
    for (const auto& s : r.seeds) list += fmt::format("{}{} {}", list.empty() ? "" : ", ", s.case_name, s.seed);
    out += fmt::format("seeds (SplitMix64) of the perturbed cases: {}\n", list);
  }
  if (!LDBL_MANT_DIG || LDBL_MANT_DIG <= DBL_MANT_DIG)
    out += "note: long double is no wider than double on this platform; reference tolerances are scaled accordingly\n";
  out += skipped_section(r);
  out += failures_section(r);
  const std::size_t n_fail = r.count(CheckStatus::fail), n_error = r.count(CheckStatus::error), n_skipped = r.count(CheckStatus::skipped);
  const int code = exit_code(r);
  out += fmt::format("\nRESULT: {} ({} checks: {} pass, {} fail, {} error{}){}\n", code == 0 ? "PASS" : code == 1 ? "FAIL" : "ERROR",
                     r.checks.size(), r.count(CheckStatus::pass), n_fail, n_error,
                     n_skipped ? fmt::format(", {} skipped", n_skipped) : std::string(),
                     with_time ? fmt::format(" in {:.2f} s", r.seconds) : std::string());
  return out;
}

namespace {

/// The sha256 of a file's bytes, or null when it cannot be read (a suite built in memory).
nlohmann::ordered_json file_sha256(const std::string& path) {
  if (path.empty()) return nullptr;
  try {
    return sha256_hex(read_file(path));
  } catch (const InputError&) {
    return nullptr;
  }
}

/// The machine and compiler a run was made with: what a comparison of two runs needs to know.
nlohmann::ordered_json machine_json() {
  nlohmann::ordered_json m;
  utsname u{};
  if (uname(&u) == 0) {
    m["system"] = std::string(u.sysname) + " " + u.release;
    m["arch"] = u.machine;
  }
  std::string cpu;
  try {
    const std::string info = read_file("/proc/cpuinfo");
    const auto at = info.find("model name");
    if (at != std::string::npos) {
      const auto colon = info.find(':', at), end = info.find('\n', at);
      if (colon != std::string::npos && colon < end) cpu = std::string(trim(std::string_view(info).substr(colon + 1, end - colon - 1)));
    }
  } catch (const InputError&) {
  }
  m["cpu"] = cpu.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(cpu);
  m["hardware_threads"] = std::thread::hardware_concurrency();
  return m;
}

std::string compiler_name() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

}  // namespace

std::string results_json(const RunResult& r) {
  nlohmann::ordered_json j;
  j["format"] = "mfverify-results-" + std::to_string(kResultsFormat);
  j["suite"] = r.suite_name;
  j["suite_path"] = display_path(r.suite_path);
  j["suite_sha256"] = file_sha256(r.suite_path);
  j["tolerances"] = display_path(r.tolerance_source);
  j["tolerances_sha256"] = file_sha256(r.tolerance_source);
  j["mfverify_version"] = MFV_VERSION;
  j["compiler"] = compiler_name();
  j["machine"] = machine_json();
  j["long_double_digits"] = LDBL_MANT_DIG;
  j["seconds"] = r.seconds;
  j["exit_code"] = exit_code(r);
  j["skip_policy"] = r.skip_policy == SkipPolicy::fail ? "fail" : "warn";
  const auto counts = [&](int origin) {  // -1 all, 0 library, 1 user
    std::array<std::size_t, 4> n{};
    for (const auto& c : r.checks)
      if (origin < 0 || c.user == (origin == 1)) ++n[static_cast<std::size_t>(c.status)];
    return nlohmann::ordered_json{{"pass", n[0]}, {"fail", n[1]}, {"error", n[2]}, {"skipped", n[3]}};
  };
  j["counts"] = counts(-1);
  j["counts_by_origin"] = {{"user", counts(1)}, {"library", counts(0)}};
  auto& seeds = j["seeds"] = nlohmann::ordered_json::array();
  for (const auto& s : r.seeds)
    seeds.push_back({{"case", s.case_name}, {"generator", "SplitMix64"}, {"seed", s.seed},
                     {"perturbation_over_dx", static_cast<double>(s.perturbation)}});
  auto& checks = j["checks"] = nlohmann::ordered_json::array();
  for (const auto& c : r.checks) {
    nlohmann::ordered_json e{{"id", c.id}, {"type", c.type}, {"status", to_string(c.status)}, {"origin", c.user ? "user" : "library"}};
    if (c.status == CheckStatus::skipped) {
      e["skip"] = to_string(c.skip);
      e["fails_the_run"] = r.fails_the_run(c);
    }
    if (!c.case_name.empty()) e["case"] = c.case_name;
    if (!c.kernel.empty()) e["kernel"] = c.kernel;
    if (!c.scheme.empty()) e["scheme"] = c.scheme;
    if (c.dimension) e["dimension"] = c.dimension;
    if (!c.particle_class.empty()) e["class"] = c.particle_class;
    if (!c.derivative.empty()) e["derivative"] = c.derivative;
    if (c.type == "reproduction" || c.type == "moments") {
      e["claimed"] = c.claimed;
      e["achieved"] = c.achieved;
      e["achieved_is_lower_bound"] = c.achieved_is_lower_bound;
      e["better_than_claimed"] = c.better;
    }
    if (c.type == "reproduction" || c.type == "moments" || c.type == "same-as") {
      e["particles"] = c.n_particles;
      e["not_evaluated"] = c.n_not_evaluated;
    }
    e["worst_error_over_tolerance"] = c.worst_ratio;
    if (c.convergence) {
      const auto& n = *c.convergence;
      nlohmann::ordered_json v{{"observed_order", number_or_null(n.observed)},
                               {"observed_order_linf", number_or_null(n.observed_linf)},
                               {"expected_order", n.expected},
                               {"band", n.band},
                               {"two_sided", n.two_sided}};
      auto& pairwise = v["pairwise_orders"] = nlohmann::ordered_json::array();
      for (const double p : n.pairwise) pairwise.push_back(number_or_null(p));
      auto& levels = v["levels"] = nlohmann::ordered_json::array();
      for (const auto& l : n.levels)
        levels.push_back({{"dx", l.dx}, {"h", l.h}, {"particles", l.particles}, {"l2", number_or_null(l.l2)}, {"linf", number_or_null(l.linf)}});
      e["convergence"] = v;
    }
    if (!c.message.empty()) e["message"] = c.message;
    checks.push_back(e);
  }
  return j.dump(1) + "\n";
}

std::string results_junit(const RunResult& r) {
  std::map<std::string, std::vector<const CheckResult*>> by_type;
  for (const auto& c : r.checks) by_type[c.type].push_back(&c);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format("<testsuites name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\" time=\"{:.3f}\">\n",
                     xml_escape(r.suite_name), r.checks.size(), r.count(CheckStatus::fail), r.count(CheckStatus::error),
                     r.count(CheckStatus::skipped), r.seconds);
  for (const auto& [type, list] : by_type) {
    std::size_t f = 0, e = 0, sk = 0;
    for (const auto* c : list) {
      f += c->status == CheckStatus::fail || r.fails_the_run(*c);
      e += c->status == CheckStatus::error;
      sk += c->status == CheckStatus::skipped && !r.fails_the_run(*c);
    }
    out += fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\">\n", xml_escape(type),
                       list.size(), f, e, sk);
    for (const auto* c : list) {
      const auto slash = c->id.rfind('/');
      const std::string classname = c->id.substr(0, slash == std::string::npos ? 0 : slash);
      const std::string name = slash == std::string::npos ? c->id : c->id.substr(slash + 1);
      out += fmt::format("    <testcase classname=\"{}\" name=\"{}\"", xml_escape(classname), xml_escape(name));
      if (c->status == CheckStatus::pass) {
        out += "/>\n";
        continue;
      }
      if (c->status == CheckStatus::skipped && !r.fails_the_run(*c)) {
        out += fmt::format(">\n      <skipped message=\"{}\"/>\n    </testcase>\n", xml_escape(to_string(c->skip) + std::string(": ") + c->message));
        continue;
      }
      const char* tag = c->status == CheckStatus::error ? "error" : "failure";
      out += fmt::format(">\n      <{} message=\"{}\">{}</{}>\n    </testcase>\n", tag, xml_escape(c->message), xml_escape(c->id + ": " + c->message), tag);
    }
    out += "  </testsuite>\n";
  }
  out += "</testsuites>\n";
  return out;
}

namespace {

std::optional<std::string> string_member(const nlohmann::json& o, const char* key) {
  if (!o.is_object() || !o.contains(key) || !o[key].is_string()) return std::nullopt;
  return o[key].get<std::string>();
}

std::optional<double> number_member(const nlohmann::json& o, const char* key) {
  if (!o.is_object() || !o.contains(key) || !o[key].is_number()) return std::nullopt;
  return o[key].get<double>();
}

}  // namespace

ResultsFile read_results_file(const std::string& path) {
  return parse_results_text(read_file(path), path);  // InputError "PATH: cannot read: ..."
}

ResultsFile parse_results_text(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a results file (not JSON: " + e.what() + ")");
  }
  ResultsFile r;
  r.path = path;
  const auto format = string_member(j, "format");
  const std::string prefix = "mfverify-results-";
  if (!format || format->rfind(prefix, 0) != 0) throw InputError(path + ": not a results file (written by mfverify run --json)");
  const std::string version = format->substr(prefix.size());
  if (version.empty() || version.size() > 3 || !std::all_of(version.begin(), version.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw InputError(path + ": unknown results format '" + *format + "'");
  r.format = std::stoi(version);
  if (r.format < 1 || r.format > kResultsFormat)
    throw InputError(fmt::format("{}: results format {} (written by a newer mfverify); this one reads formats 1 to {}", path, r.format,
                                 kResultsFormat));
  r.suite = string_member(j, "suite").value_or("");
  r.suite_sha256 = string_member(j, "suite_sha256").value_or("");
  r.seconds = number_member(j, "seconds");
  r.mfverify_version = string_member(j, "mfverify_version").value_or("");
  r.tolerances_sha256 = string_member(j, "tolerances_sha256").value_or("");
  r.compiler = string_member(j, "compiler").value_or("");
  if (j.contains("machine") && j["machine"].is_object()) {
    const auto& m = j["machine"];
    const auto cpu = string_member(m, "cpu");
    r.machine = string_member(m, "system").value_or("?") + " " + string_member(m, "arch").value_or("?") + (cpu ? ", " + *cpu : "");
    if (const auto t = number_member(m, "hardware_threads")) r.machine += fmt::format(", {} threads", *t);
  }
  if (!j.contains("checks") || !j["checks"].is_array()) throw InputError(path + ": 'checks' must be an array (written by mfverify run --json)");
  std::set<std::string> seen;
  std::size_t k = 0;
  for (const auto& c : j["checks"]) {
    ++k;
    StoredCheck s;
    const auto id = string_member(c, "id");
    const auto status = string_member(c, "status");
    if (!id || !status)
      throw InputError(path + ": check " + std::to_string(k) + ": expected an object with string members 'id' and 'status'");
    s.id = *id;
    s.status = *status;
    if (s.status != "pass" && s.status != "fail" && s.status != "error" && s.status != "skipped")
      throw InputError(path + ": check " + std::to_string(k) + " (" + s.id + "): unknown status '" + s.status + "'");
    if (!seen.insert(s.id).second) throw InputError(path + ": check " + std::to_string(k) + ": the id " + s.id + " appears twice");
    s.type = string_member(c, "type").value_or("");
    s.scheme = string_member(c, "scheme").value_or("");
    s.fails_the_run = c.contains("fails_the_run") && c["fails_the_run"].is_boolean() && c["fails_the_run"].get<bool>();
    if (const auto v = number_member(c, "claimed")) s.claimed = static_cast<int>(*v);
    if (const auto v = number_member(c, "achieved")) s.achieved = static_cast<int>(*v);
    s.worst_ratio = number_member(c, "worst_error_over_tolerance").value_or(0);
    if (c.contains("convergence") && c["convergence"].is_object())
      if (const auto v = number_member(c["convergence"], "observed_order")) s.observed_order = *v;
    s.message = string_member(c, "message").value_or("");
    r.checks.push_back(std::move(s));
  }
  return r;
}

std::vector<std::string> failed_ids_from_json(const std::string& path) {
  std::vector<std::string> ids;
  for (const auto& c : read_results_file(path).checks)
    if (c.failing()) ids.push_back(c.id);
  return ids;
}

}  // namespace mfv::verify
