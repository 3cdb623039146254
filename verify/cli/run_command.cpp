#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/particle_files/particle_file.hpp"
#include "mfv/verify/ranks/ranks.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace mfv::cli {


namespace {

/// A progress line on standard error for runs longer than two seconds, redrawn in place: only on
/// a terminal (a log or a pipe gets nothing).
std::function<void(std::size_t, std::size_t, const std::string&)> progress_line() {
  if (isatty(fileno(stderr)) == 0) return {};
  const auto start = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [start](std::size_t done, std::size_t total, const std::string& name) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count();
    if (seconds < 2) return;
    std::fprintf(stderr, "\r\033[K  case %zu/%zu: %s (%.0f s)", done + 1, total, name.c_str(), seconds);
    std::fflush(stderr);
  };
}

/// Ends the progress line, if one was drawn.
void end_progress_line() {
  if (isatty(fileno(stderr)) != 0) std::fputs("\r\033[K", stderr);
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
      "Your own schemes (--plugin, --external): a suite that names them in [[scheme]] runs as it is;\n"
      "a suite that does not (the default one) gets them added, and runs only the checks derived from\n"
      "their claims, without its own schemes unless --with-builtins. A check that cannot run is\n"
      "reported as skipped with its reason (docs/plugins.md, docs/external.md: which checks each\n"
      "kind of scheme gets). Suite format: docs/suites.md.\n\n"
      "Under mpiexec the cases and checks are spread over the ranks and the studies decomposed (a\n"
      "study whose case cannot be runs whole on one rank); the results are those of one rank, bit\n"
      "for bit (docs/mpi.md).");
  run->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  run->add_option("--json", o.json, "write every check result as JSON to FILE");
  run->add_option("--junit", o.junit, "write JUnit XML to FILE");
  run->add_option("--filter", o.filters, "run only checks whose id matches GLOB (repeatable)");
  run->add_option("--rerun-failed", o.rerun, "run only the checks that failed in a previous --json FILE");
  run->add_option("--report", o.report, "also write the summary as a Markdown report to FILE");
  run->add_option("--vtk", o.vtk,
                  "write a per-particle map of every failing reproduction check to DIR as VTK XML (.vtu, for ParaView):\n"
                  "each particle's class and, per output, the achieved degree and the worst error / tolerance (docs/formats.md)");
  run->add_flag("--quiet", o.quiet, "print only failures and the verdict");
  run->add_flag("--progress", o.progress, "a progress bar on standard error for convergence studies");
  add_scheme_options(run, o.schemes);
  run->add_option("--skipped", o.skipped,
                  "fail: a check the suite asks of one of its own schemes that cannot run fails the run; warn: "
                  "skipped checks are reported, never failed")
      ->check(CLI::IsMember({"fail", "warn"}))
      ->capture_default_str();
  run->add_flag("--with-builtins", o.with_builtins, "with --plugin or --external: keep the suite's own schemes and canaries too");

}

namespace {

/// One .vtu per map in dir: the particles, their class (its index: docs/formats.md), evaluated
/// (0 or 1), and per output achieved_NAME (the degree; -1 constants fail, -2 not evaluated) and
/// ratio_NAME (worst error / tolerance over the claimed degrees).
void write_maps(const std::string& dir, const std::vector<verify::ParticleMap>& maps) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--vtk " + dir + ": cannot create the directory: " + ec.message());
  for (const auto& m : maps) {
    ParticleColumns c;
    const std::size_t n = m.positions.size();
    const auto add = [&](const std::string& name, bool integer, const auto& value) { add_column(c, name, integer, n, value); };
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < m.dimension; ++a) add(axes[a], false, [&](std::size_t i) { return m.positions[i][static_cast<std::size_t>(a)]; });
    add("class", true, [&](std::size_t i) { return m.particle_class[i]; });
    add("evaluated", true, [&](std::size_t i) { return m.achieved.empty() || m.achieved[0][i] != -2 ? 1 : 0; });
    for (std::size_t o = 0; o < m.outputs.size(); ++o) {
      add("achieved_" + m.outputs[o], true, [&](std::size_t i) { return m.achieved[o][i]; });
      add("ratio_" + m.outputs[o], false, [&](std::size_t i) { return m.ratio[o][i]; });
    }
    std::string name = m.id;
    std::replace(name.begin(), name.end(), '/', '_');
    write_particle_columns((std::filesystem::path(dir) / (name + ".vtu")).string(), c, {}, false);
  }
  std::printf("particle maps: %zu failing reproduction check(s) in %s\n", maps.size(), dir.c_str());
}

}  // namespace

int run_command(const RunArgs& o) {
  const auto added = load_schemes(o.schemes);
  if (o.with_builtins && added.empty()) throw InputError("--with-builtins needs --plugin or --external");
  auto suite = verify::load_suite(o.suite);
  if (!added.empty()) verify::adopt_schemes(suite, added, o.with_builtins);
  verify::RunOptions options;
  options.filters = o.filters;
  options.progress = o.progress;
  options.skipped = o.skipped == "warn" ? verify::SkipPolicy::warn : verify::SkipPolicy::fail;
  options.on_case = progress_line();
  options.particle_maps = !o.vtk.empty();
  const auto& ranks = verify::process_ranks();
  options.ranks = &ranks;
  if (!o.rerun.empty()) {
    options.only = verify::failed_ids_from_json(o.rerun);
    if (options.only.empty()) {
      std::printf("mfverify run: no failed checks in %s, nothing to rerun\n", o.rerun.c_str());
      return exit_code::ok;
    }
  }
  const auto result = verify::run_suite(suite, options);
  end_progress_line();
  if (result.checks.empty())
    throw InputError("no check of suite '" + suite.name + "' matches " +
                     (options.only.empty() ? std::string("the filters") : "the failed checks of " + o.rerun + (o.filters.empty() ? "" : " and the filters")));
  if (!ranks.root()) return verify::exit_code(result);  // every rank has the result; rank 0 alone writes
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
  if (!o.vtk.empty()) write_maps(o.vtk, result.maps);
  return verify::exit_code(result);
}

}  // namespace mfv::cli
