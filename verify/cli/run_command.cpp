#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <cstdio>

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

}  // namespace

void register_run(CLI::App& app, RunArgs& o) {
  o.suite = data_path("verify/suites/default.toml");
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
  run->add_option("--external", o.external.command,
                  "check a scheme run as a subprocess: CMD gets --particles IN.csv --out OUT.csv --kernel K --h H "
                  "--dimension D --outputs LIST appended (docs/external.md)");
  run->add_option("--name", o.external.name, "with --external: the scheme's name")->capture_default_str();
  run->add_option("--claims", o.external.claims,
                  "with --external (required): reproduced degree per derivative order, value first, e.g. 0,1 for CSPM");
  run->add_option("--dimensions", o.external.dimensions, "with --external: dimensions it supports")->capture_default_str();
  run->add_option("--epsilon", o.external.epsilon, "with --external: unit round-off of its arithmetic (default: double's)");
  run->add_option("--timeout", o.external.timeout, "with --external: seconds per call before it is killed")->capture_default_str();
  run->add_option("--same-as", o.external.same_as, "with --external: a built-in scheme it claims to equal (values compared)");
  run->add_flag("--piecewise", o.external.piecewise, "with --external: its claims hold for a different polynomial per side");
  run->add_flag("--prior-gradient", o.external.prior_gradient, "with --external: it reads a prior gradient (columns f_x, f_y, f_z)");
  run->add_flag("--with-builtins", o.with_builtins, "with --plugin or --external: keep the suite's own schemes and canaries too");

}

int run_command(const RunArgs& o) {
  std::vector<std::string> added;
  for (const auto& path : o.plugins) {
    const auto p = verify::load_plugin(path);
    added.insert(added.end(), p.schemes.begin(), p.schemes.end());
    if (!p.schemes.empty()) std::fprintf(stderr, "plugin %s (%s): %zu scheme(s)\n", p.name.c_str(), path.c_str(), p.schemes.size());
  }
  if (o.external.command.empty() && (!o.external.claims.empty() || !o.external.same_as.empty() || o.external.piecewise || o.external.prior_gradient))
    throw InputError("--claims, --same-as, --piecewise and --prior-gradient describe an --external scheme; give --external CMD");
  if (!o.external.command.empty()) {
    verify::ExternalSpec e;
    e.name = o.external.name;
    e.command = o.external.command;
    e.dimensions = 0;
    for (const auto& d : split_list(o.external.dimensions, "--dimensions")) {
      if (d < 1 || d > 3) throw InputError("--dimensions: " + std::to_string(d) + " is not 1, 2 or 3");
      e.dimensions |= 1u << (d - 1);
    }
    if (o.external.claims.empty()) throw InputError("--external needs --claims (e.g. --claims 0,1 for value and gradient)");
    e.claimed_degree = split_list(o.external.claims, "--claims");
    e.piecewise = o.external.piecewise;
    e.needs_prior_gradient = o.external.prior_gradient;
    e.epsilon = o.external.epsilon;
    e.timeout = o.external.timeout;
    e.same_as = o.external.same_as;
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
  if (!o.report.empty())  // without the wall time: the same bytes on every run of the same suite
    write_output(o.report, "# Suite '" + suite.name + "'\n\nWritten by `mfverify run " + verify::display_path(o.suite) +
                               " --report " + verify::display_path(o.report) + "` (regenerate it with that command).\n\n```\n" +
                               verify::console_summary(result, false) + "```\n");
  if (o.quiet) {
    const auto pos = summary.find("\nFAILURES");
    summary = pos == std::string::npos ? summary.substr(summary.rfind("\nRESULT")) : summary.substr(pos);
  }
  std::fputs(summary.c_str(), stdout);
  if (!o.json.empty()) write_output(o.json, verify::results_json(result));
  if (!o.junit.empty()) write_output(o.junit, verify::results_junit(result));
  return verify::exit_code(result);
}

}  // namespace mfv::cli
