#include "mfv/verify/runner/mutants.hpp"

#include "mfv/core/format.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>
#include <fnmatch.h>

#include <algorithm>
#include <chrono>

namespace mfv::verify {

MutantSummary run_mutants(const Suite& suite, const std::vector<std::string>& schemes, const std::string& twin_glob,
                          const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MutantSummary s;
  for (const auto& name : schemes) {
    MutantOutcome o;
    o.scheme = name;
    o.same_as = same_as_of(name);
    o.twin = fnmatch(twin_glob.c_str(), name.c_str(), 0) == 0;
    Suite one = suite;
    adopt_schemes(one, {name}, false);
    const auto r = run_suite(one, options);
    o.n_checks = r.checks.size();
    for (const auto& c : r.checks) {
      if (c.type == "same-as") o.same_as_worst = std::max(o.same_as_worst, c.worst_ratio);
      if (c.status == CheckStatus::pass || c.status == CheckStatus::skipped) continue;  // a skip flags nothing
      o.flagged = true;
      ++o.failing_by_type[c.status == CheckStatus::error ? "error" : c.type];
      if (o.first_failure.empty()) o.first_failure = c.id + ": " + c.message;
    }
    if (o.twin) {
      ++s.twins;
      s.false_alarms += o.flagged;
    } else {
      ++s.mutants;
      s.killed += o.flagged;
      s.unexplained += !o.flagged && o.same_as.empty();
    }
    s.outcomes.push_back(std::move(o));
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

std::string mutants_report(const MutantSummary& s) {
  std::string out = fmt::format("{:<40} {:<9} {}\n", "scheme", "verdict", "failing checks by type (first failure)");
  for (const auto& o : s.outcomes) {
    std::string by;
    for (const auto& [type, n] : o.failing_by_type) by += fmt::format("{}{} {}", by.empty() ? "" : ", ", type, n);
    std::string verdict;
    if (o.twin) verdict = o.flagged ? "FALSE-ALARM" : "pass";
    else verdict = o.flagged ? "killed" : "SURVIVED";
    out += fmt::format("{:<40} {:<9} {}\n", o.scheme, verdict, o.flagged ? by : fmt::format("- ({} checks pass)", o.n_checks));
    if (o.flagged) {
      std::string first = o.first_failure;
      if (first.size() > 220) first = first.substr(0, 217) + "...";
      out += fmt::format("{:<40}           {}\n", "", first);
    }
  }
  out += fmt::format("\nkill rate: {} of {} mutants flagged ({:.1f} %)\n", s.killed, s.mutants,
                     s.mutants ? 100.0 * static_cast<double>(s.killed) / static_cast<double>(s.mutants) : 0.0);
  for (const auto& o : s.outcomes) {
    if (o.twin || o.flagged) continue;
    if (o.same_as.empty())
      out += fmt::format("survivor {}: UNEXPLAINED (it claims no equality with a built-in; nothing shows it equivalent)\n", o.scheme);
    else
      out += fmt::format("survivor {}: equals {} to round-off in every same-as check run (every case, kernel, class and "
                         "output selected; worst err / tol {:.3g}): equivalent on these cases (docs/plugins.md explains why)\n",
                         o.scheme, o.same_as, o.same_as_worst);
  }
  out += fmt::format("unmutated twins: {} of {} pass ({} false alarms)\n", s.twins - s.false_alarms, s.twins, s.false_alarms);
  out += fmt::format("RESULT: {} in {:.1f} s\n", mutants_exit_code(s) == 0 ? "PASS" : "FAIL", s.seconds);
  return out;
}

int mutants_exit_code(const MutantSummary& s) { return s.false_alarms == 0 && s.unexplained == 0 ? 0 : 1; }

}  // namespace mfv::verify
