#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/results.hpp"
#include "mfv/verify/runner.hpp"

#include <cstdio>

namespace mfv::cli {

namespace {
std::string default_suite() { return std::string(MFV_SOURCE_DIR) + "/verify/suites/default.toml"; }
}  // namespace

void register_run(CLI::App& app, RunOptions& o) {
  o.suite = default_suite();
  auto* run = app.add_subcommand("run", "Run a verification suite (default: the pre-merge suite) and report");
  run->footer(
      "Runs every check of the suite: reproduction (achieved polynomial degree per scheme, derivative\n"
      "and particle class against the claim), moment conditions of the effective weights, stored\n"
      "references, published values and the must-fail canary. Prints the matrix and every failure;\n"
      "exit 0 all pass, 1 a check failed, 2 a check could not run (bad input, missing reference).\n\n"
      "Filters are glob patterns on check ids, e.g. 'reproduction/*/cubic/rdsph2/*' or 'published/*'.\n"
      "Suite format: docs/suites.md.");
  run->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  run->add_option("--json", o.json, "write every check result as JSON to FILE");
  run->add_option("--junit", o.junit, "write JUnit XML to FILE");
  run->add_option("--filter", o.filters, "run only checks whose id matches GLOB (repeatable)");
  run->add_option("--rerun-failed", o.rerun, "run only the checks that failed in a previous --json FILE");
  run->add_option("--report", o.report, "also write the summary as a Markdown report to FILE");
  run->add_flag("--quiet", o.quiet, "print only failures and the verdict");
  run->add_flag("--progress", o.progress, "a progress bar on standard error for convergence studies");

  auto* bless = app.add_subcommand("bless", "Recompute and write the stored references of a suite, printing the diff");
  bless->footer(
      "The only way reference files are written: recomputes every value of the suite's reference\n"
      "checks, prints what changed against the previous file (added, removed, changed values with\n"
      "their difference and tolerance), and writes the file atomically. A changed reference is a\n"
      "reviewed change: commit it with the diff in the message.");
  bless->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  bless->add_option("--filter", o.filters, "re-bless only the references whose id matches GLOB");
  bless->add_flag("--dry-run", o.dry_run, "print the diff, write nothing");

  auto* oracle = app.add_subcommand("oracle", "Recompute a suite's stored references in 50 digits and report their digits");
  oracle->footer(
      "Every stored long double reference value is recomputed by the independent 50-digit twin\n"
      "(automatic differentiation of the kernels, unscaled Gaussian elimination); prints how many\n"
      "significant digits each stored value holds. Exit 1 if a value is outside its own tolerance.");
  oracle->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
}

int run_run(const RunOptions& o) {
  const auto suite = verify::load_suite(o.suite);
  verify::RunOptions options;
  options.filters = o.filters;
  options.progress = o.progress;
  if (!o.rerun.empty()) {
    options.only = verify::failed_ids_from_json(o.rerun);
    if (options.only.empty()) {
      std::printf("mfverify run: no failed checks in %s, nothing to rerun\n", o.rerun.c_str());
      return exit_code::ok;
    }
  }
  const auto result = verify::run_suite(suite, options);
  if (result.checks.empty()) throw InputError("no check of suite '" + suite.name + "' matches the filters");
  std::string summary = verify::console_summary(result);
  if (!o.report.empty())
    write_output(o.report, "# Suite '" + suite.name + "'\n\nWritten by `mfverify run --report`; regenerate with `./scripts/main-job.sh`.\n\n```\n" +
                               summary + "```\n");
  if (o.quiet) {
    const auto pos = summary.find("\nFAILURES");
    summary = pos == std::string::npos ? summary.substr(summary.rfind("\nRESULT")) : summary.substr(pos);
  }
  std::fputs(summary.c_str(), stdout);
  if (!o.json.empty()) write_output(o.json, verify::results_json(result));
  if (!o.junit.empty()) write_output(o.junit, verify::results_junit(result));
  return verify::exit_code(result);
}

int run_bless(const RunOptions& o) {
  const auto suite = verify::load_suite(o.suite);
  verify::RunOptions options;
  options.filters = o.filters;
  std::fputs(verify::bless_references(suite, options, o.dry_run).c_str(), stdout);
  if (o.dry_run) std::puts("(dry run: nothing written)");
  return exit_code::ok;
}

int run_oracle(const RunOptions& o) {
  const auto suite = verify::load_suite(o.suite);
  double min_digits = 0;
  const std::string report = verify::oracle_report(suite, min_digits);
  std::fputs(report.c_str(), stdout);
  return report.find("OUTSIDE TOLERANCE") == std::string::npos ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
