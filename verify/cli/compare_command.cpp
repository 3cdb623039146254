#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/reports/compare.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace mfv::cli {

void register_compare(CLI::App& app, CompareArgs& o) {
  auto* cmd = app.add_subcommand("compare", "What changed between two runs of one suite (mfverify run --json): BASE against HEAD");
  cmd->footer(
      "Matches the checks of the two results files by id and lists, in this order: newly failing (failing\n"
      "in HEAD, not in BASE; also a check new in HEAD that fails), achieved degree lowered (reproduction\n"
      "and moments), drift (passing in both, worst error / tolerance grown by more than --drift times,\n"
      "counted from the policy's floor), observed order moved (convergence, results format 3), newly\n"
      "passing, achieved degree raised, checks added and removed. The policy's numbers and their\n"
      "rationale are data (reference/compare.toml). --markdown writes the same for a CI job summary or a\n"
      "pull-request comment.\n\n"
      "Exit status: 0 nothing got worse, 1 a new failure or a lower degree (with --fail-on-drift also\n"
      "drift or a moved order), 2 bad input (a file missing, damaged, of another suite or of a newer\n"
      "results format: nothing is written).");
  cmd->add_option("base", o.base, "results file of the base (e.g. main)")->required();
  cmd->add_option("head", o.head, "results file of the head (e.g. the branch)")->required();
  add_compare_options(cmd, o.markdown, o.drift, o.fail_on_drift, o.policy);
}

void add_compare_options(CLI::App* cmd, std::string& markdown, std::string& drift, bool& fail_on_drift, std::string& policy) {
  cmd->add_option("--markdown", markdown, "also write the comparison as Markdown to FILE");
  cmd->add_option("--drift", drift, "drift factor (default: the policy's)");
  cmd->add_flag("--fail-on-drift", fail_on_drift, "exit 1 on drift or a moved order too");
  cmd->add_option("--policy", policy, "the comparison's policy (TOML, default reference/compare.toml)");
}

verify::ComparePolicy compare_policy(const std::string& path, const std::string& drift) {
  auto policy = verify::read_compare_policy(path.empty() ? data_path("reference/compare.toml") : path);
  if (!drift.empty()) {
    policy.drift = static_cast<double>(parse_option_number("--drift", drift));
    if (!(policy.drift > 1)) throw InputError("option --drift: a factor above 1, got '" + drift + "'");
    policy.source += " (drift from --drift)";
  }
  return policy;
}

int compare_command(const CompareArgs& o) {
  const auto policy = compare_policy(o.policy, o.drift);
  return report_comparison(verify::read_results_file(o.base), verify::read_results_file(o.head), policy, o.markdown, o.fail_on_drift);
}

int report_comparison(const verify::ResultsFile& base, const verify::ResultsFile& head, const verify::ComparePolicy& policy,
                      const std::string& markdown, bool fail_on_drift) {
  const auto c = verify::compare_results(base, head, policy);
  std::fputs(verify::comparison_text(c, base, head, policy).c_str(), stdout);
  if (!markdown.empty()) write_output(markdown, verify::comparison_markdown(c, base, head, policy));
  return c.worse() || (fail_on_drift && c.drifted()) ? exit_code::check_failed : exit_code::ok;
}

}  // namespace mfv::cli
