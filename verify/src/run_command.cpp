#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/verify/mutants.hpp"
#include "mfv/verify/random_configs.hpp"
#include "mfv/verify/registry.hpp"
#include "mfv/verify/results.hpp"
#include "mfv/verify/runner.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <map>

namespace mfv::cli {

namespace {
/// "0,1,-1" -> {0, 1, -1}; InputError naming the option otherwise.
std::vector<int> split_list(const std::string& text, const std::string& option) {
  std::vector<int> out;
  for (const auto& cell : split_commas(text)) {
    const auto v = parse_integer(cell);
    if (!v || *v < -1 || *v > 3) throw InputError(option + ": '" + cell + "' is not an integer from -1 to 3 (a comma-separated list)");
    out.push_back(static_cast<int>(*v));
  }
  return out;
}

std::string default_suite() { return data_path("verify/suites/default.toml"); }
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
  run->add_option("--plugin", o.plugins, "load the schemes of a plugin (shared library, docs/plugins.md) and run the suite's "
                                         "reproduction and moment checks on them (repeatable)");
  run->add_option("--external", o.external,
                  "check a scheme run as a subprocess: CMD gets --particles IN.csv --out OUT.csv --kernel K --h H "
                  "--dimension D --outputs LIST appended (docs/external.md)");
  run->add_option("--name", o.external_name, "with --external: the scheme's name")->capture_default_str();
  run->add_option("--claims", o.external_claims,
                  "with --external (required): reproduced degree per derivative order, value first, e.g. 0,1 for CSPM");
  run->add_option("--dimensions", o.external_dimensions, "with --external: dimensions it supports")->capture_default_str();
  run->add_option("--epsilon", o.external_epsilon, "with --external: unit round-off of its arithmetic (default: double's)");
  run->add_option("--timeout", o.external_timeout, "with --external: seconds per call before it is killed")->capture_default_str();
  run->add_option("--same-as", o.external_same_as, "with --external: a built-in scheme it claims to equal (values compared)");
  run->add_flag("--piecewise", o.external_piecewise, "with --external: its claims hold for a different polynomial per side");
  run->add_flag("--prior-gradient", o.external_prior, "with --external: it reads a prior gradient (columns f_x, f_y, f_z)");
  run->add_flag("--with-builtins", o.with_builtins, "with --plugin or --external: keep the suite's own schemes and canaries too");

  auto* bless = app.add_subcommand("bless", "Recompute and write the stored references of a suite, printing the diff");
  bless->footer(
      "The only way reference files are written: recomputes every value of the suite's reference\n"
      "checks, prints what changed against the previous file (added, removed, changed values with\n"
      "their difference and tolerance), and writes the file atomically. A changed reference is a\n"
      "reviewed change: commit it with the diff in the message.");
  bless->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  bless->add_option("--filter", o.filters, "re-bless only the references whose id matches GLOB");
  bless->add_flag("--dry-run", o.dry_run, "print the diff, write nothing");

  auto* mutants = app.add_subcommand("mutants", "Detection power: run the suite on deliberately broken schemes and print the kill rate");
  mutants->footer(
      "Loads a plugin of mutants (default: the one built with mfverify, verify/mutants/mutants.cpp:\n"
      "sign errors, a dropped Taylor term, a wrong factorial, wrong h powers, a missing self term,\n"
      "transposed matrices, a dropped neighbour shell, the wrong neighbour subset, kernel derivatives\n"
      "w.r.t. the wrong argument, V = rho/m, float arithmetic, ...) and runs the suite's reproduction,\n"
      "moment and same-as checks on each, alone. Prints which checks flagged each mutant, the kill\n"
      "rate and the survivors with what shows them equivalent. Schemes matching --twins are the\n"
      "unmutated twins: they must pass. Exit 0 when no twin fails and every survivor is equivalent\n"
      "to the scheme it claims to equal; 1 otherwise.");
  mutants->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  mutants->add_option("--plugin", o.plugins, "plugin of mutants (default: the built-in mutants)");
  mutants->add_option("--filter", o.filters, "run only checks whose id matches GLOB (repeatable)");
  mutants->add_option("--twins", o.twins, "glob of the unmutated twins' names")->capture_default_str();

  auto* random = app.add_subcommand("random", "No false alarms: reproduction and moment checks on seeded random configurations");
  random->footer(
      "Draws --count configurations from SplitMix64(--seed): dimension 1-3, lattice size, spacing\n"
      "10^U(-2,0), perturbation 0-0.3 dx, grading 1-1.05, one of the four kernels, support 3-4 times the\n"
      "largest spacing (4.2-5 in 1D), and a half-space or sphere interface in about two cases of three\n"
      "(docs/suites.md). Runs the reproduction and moment\n"
      "checks of every built-in scheme (or --scheme, or the schemes of --plugin) with the default\n"
      "tolerances; a correct scheme must pass them all. Prints the failures with their configuration.\n"
      "Exit 0 when every check passes, 1 otherwise.");
  random->add_option("--count", o.random_count, "number of configurations")->capture_default_str();
  random->add_option("--seed", o.random_seed, "seed of the configuration generator")->capture_default_str();
  random->add_option("--scheme", o.random_schemes, "scheme to check (repeatable; default: every built-in)");
  random->add_option("--plugin", o.plugins, "check the schemes of a plugin instead (repeatable)");
  random->add_flag("--progress", o.progress, "print a line per 100 configurations on standard error");
  random->add_option("--case", o.random_case, "run only configuration K (0-based) of the draw and print its full summary");

  auto* oracle = app.add_subcommand("oracle", "Recompute a suite's stored references in 50 digits and report their digits");
  oracle->footer(
      "Every stored long double reference value is recomputed by the independent 50-digit twin\n"
      "(automatic differentiation of the kernels, unscaled Gaussian elimination); prints how many\n"
      "significant digits each stored value holds. Exit 1 if a value is outside its own tolerance.");
  oracle->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
}

int run_run(const RunOptions& o) {
  std::vector<std::string> added;
  for (const auto& path : o.plugins) {
    const auto p = verify::load_plugin(path);
    added.insert(added.end(), p.schemes.begin(), p.schemes.end());
    if (!p.schemes.empty()) std::fprintf(stderr, "plugin %s (%s): %zu scheme(s)\n", p.name.c_str(), path.c_str(), p.schemes.size());
  }
  if (o.external.empty() && (!o.external_claims.empty() || !o.external_same_as.empty() || o.external_piecewise || o.external_prior))
    throw InputError("--claims, --same-as, --piecewise and --prior-gradient describe an --external scheme; give --external CMD");
  if (!o.external.empty()) {
    verify::ExternalSpec e;
    e.name = o.external_name;
    e.command = o.external;
    e.dimensions = 0;
    for (const auto& d : split_list(o.external_dimensions, "--dimensions")) {
      if (d < 1 || d > 3) throw InputError("--dimensions: " + std::to_string(d) + " is not 1, 2 or 3");
      e.dimensions |= 1u << (d - 1);
    }
    if (o.external_claims.empty()) throw InputError("--external needs --claims (e.g. --claims 0,1 for value and gradient)");
    e.claimed_degree = split_list(o.external_claims, "--claims");
    e.piecewise = o.external_piecewise;
    e.needs_prior_gradient = o.external_prior;
    e.epsilon = o.external_epsilon;
    e.timeout = o.external_timeout;
    e.same_as = o.external_same_as;
    verify::register_external(e);
    added.push_back(e.name);
  }
  if (o.with_builtins && added.empty()) throw InputError("--with-builtins needs --plugin or --external");
  auto suite = verify::load_suite(o.suite);
  if (!added.empty()) verify::adopt_schemes(suite, added, o.with_builtins);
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

int run_mutants(const RunOptions& o) {
  std::vector<std::string> plugins = o.plugins;
  if (plugins.empty()) plugins.push_back(mutants_plugin_path());
  std::vector<std::string> schemes;
  for (const auto& path : plugins) {
    const auto p = verify::load_plugin(path);
    schemes.insert(schemes.end(), p.schemes.begin(), p.schemes.end());
    std::printf("plugin %s (%s): %zu schemes\n", p.name.c_str(), path.c_str(), p.schemes.size());
  }
  const auto suite = verify::load_suite(o.suite);
  std::printf("suite '%s' (%s)\n\n", suite.name.c_str(), o.suite.c_str());
  verify::RunOptions options;
  options.filters = o.filters;
  const auto summary = verify::run_mutants(suite, schemes, o.twins, options);
  std::fputs(verify::mutants_report(summary).c_str(), stdout);
  return verify::mutants_exit_code(summary);
}

int run_random(const RunOptions& o) {
  std::vector<std::string> schemes = o.random_schemes;
  for (const auto& path : o.plugins) {
    const auto p = verify::load_plugin(path);
    schemes.insert(schemes.end(), p.schemes.begin(), p.schemes.end());
  }
  if (o.random_count == 0) throw InputError("--count must be at least 1");
  const auto base = verify::load_suite(default_suite());
  auto suite = verify::random_suite(o.random_count, o.random_seed, schemes, base.tolerances);
  if (o.random_case >= 0) {
    if (static_cast<std::size_t>(o.random_case) >= suite.cases.size())
      throw InputError(fmt::format("--case {}: the draw has configurations 0..{}", o.random_case, suite.cases.size() - 1));
    const auto one = suite.cases[static_cast<std::size_t>(o.random_case)];
    suite.cases = {one};
    std::printf("%s\n", verify::describe_case(one).c_str());
    const auto r = verify::run_suite(suite, {});
    std::fputs(verify::console_summary(r).c_str(), stdout);
    return verify::exit_code(r);
  }
  std::printf("mfverify random: %zu configurations from seed %llu, %zu schemes, tolerances %s\n", suite.cases.size(),
              static_cast<unsigned long long>(o.random_seed), suite.schemes.size(), base.tolerances.source.c_str());
  // In batches of 100 cases, so that progress can be shown and memory stays flat.
  std::size_t checks = 0, failed = 0, errors = 0;
  std::map<int, std::size_t> per_dim;
  std::vector<std::string> lines;
  double seconds = 0;
  for (std::size_t start = 0; start < suite.cases.size(); start += 100) {
    auto batch = suite;
    batch.cases.assign(suite.cases.begin() + static_cast<long>(start),
                       suite.cases.begin() + static_cast<long>(std::min(start + 100, suite.cases.size())));
    const auto r = verify::run_suite(batch, {});
    seconds += r.seconds;
    for (const auto& c : batch.cases) ++per_dim[c.dimension];
    for (const auto& c : r.checks) {
      ++checks;
      if (c.status == verify::CheckStatus::pass) continue;
      (c.status == verify::CheckStatus::fail ? failed : errors) += 1;
      if (lines.size() < 200) {
        std::string config;
        for (const auto& cs : batch.cases)
          if (cs.name == c.case_name || c.id.find(cs.name) != std::string::npos) config = verify::describe_case(cs);
        lines.push_back(fmt::format("{} {}: {}\n    {}", verify::to_string(c.status), c.id, c.message, config));
      }
    }
    if (o.progress) std::fprintf(stderr, "  %zu / %zu configurations, %zu checks, %zu failed\n", batch.cases.size() + start,
                                 suite.cases.size(), checks, failed + errors);
  }
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  std::printf("configurations: %zu (1D %zu, 2D %zu, 3D %zu); checks: %zu; failed: %zu; errors: %zu; %.1f s\n", suite.cases.size(),
              per_dim[1], per_dim[2], per_dim[3], checks, failed, errors, seconds);
  std::printf("RESULT: %s\n", failed + errors == 0 ? "PASS (no false alarm)" : "FAIL");
  return failed + errors == 0 ? exit_code::ok : exit_code::check_failed;
}

int run_oracle(const RunOptions& o) {
  const auto suite = verify::load_suite(o.suite);
  double min_digits = 0;
  const std::string report = verify::oracle_report(suite, min_digits);
  std::fputs(report.c_str(), stdout);
  return report.find("OUTSIDE TOLERANCE") == std::string::npos ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
