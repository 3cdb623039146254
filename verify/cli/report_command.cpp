#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/reports/convergence_report.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/reports/seed_report.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <cstdio>

namespace mfv::cli {

void register_report(CLI::App& app, ReportArgs& o) {
  auto* cmd = app.add_subcommand("report", "Write a report (Markdown, self-contained HTML, SVG plots by gnuplot, VTK)");
  cmd->footer(
      "--seed: the seed paper reproduced (Tables 1-4, Figs. 3, 7, 9, 10, conditioning and neighbour\n"
      "histograms, per-particle errors as VTK) into --out (default reports/seed).\n"
      "SUITE: runs the suite's convergence checks (with a progress bar) and writes, per study, log-log\n"
      "plots of the L2 error against h with the fitted and the expected slopes per derivative and class,\n"
      "the tables of norms and orders, and an index.\n"
      "Needs gnuplot (apt-get install gnuplot-nox).");
  o.published = data_path("reference/published/yan-xu-2015-tables.csv");
  cmd->add_flag("--seed", o.seed, "the seed paper's tables and figures");
  cmd->add_option("suite", o.suite, "a suite whose convergence checks to report");
  cmd->add_option("--out", o.out, "output directory");
  cmd->add_option("--published", o.published, "published values of the seed (CSV)")->capture_default_str();
  cmd->add_flag("--quiet", o.quiet, "no progress bar");
  add_scheme_options(cmd, o.schemes);
}

int report_command(const ReportArgs& o) {
  if (o.seed == !o.suite.empty()) throw InputError("give either --seed or a SUITE");
  if (o.seed) {
    const std::string out = o.out.empty() ? "reports/seed" : o.out;
    const auto figures = verify::write_seed_report(out, o.published);
    std::printf("seed report: %s/index.html (%zu plots and pages, %zu numbers)\n", out.c_str(), figures.files.size(), figures.numbers.size());
    return exit_code::ok;
  }
  if (o.out.empty()) throw InputError("give --out DIR for the report");
  const auto added = load_schemes(o.schemes);
  auto suite = verify::load_suite(o.suite);
  if (!added.empty()) verify::adopt_schemes(suite, added, false);
  const auto summary = verify::write_convergence_report(suite, o.out, !o.quiet,
                                                        "mfverify report " + verify::display_path(o.suite) + " --out " +
                                                            verify::display_path(o.out) + scheme_options_text(o.schemes));
  std::fputs(summary.text.c_str(), stdout);
  return summary.all_within_band ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
