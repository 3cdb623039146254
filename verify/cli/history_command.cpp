#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/history/history.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace mfv::cli {

namespace {

using verify::history::Database;

CLI::App* with_db(CLI::App* cmd, HistoryArgs& o) {
  cmd->add_option("--db", o.db, "the history database (SQLite)")->required();
  return cmd;
}

}  // namespace

void register_history(CLI::App& app, HistoryArgs& o) {
  auto* cmd = app.add_subcommand("history", "The runs of a suite over commits, in one SQLite file: record, show, report, compare");
  cmd->require_subcommand(1);
  cmd->footer(
      "One database holds the runs of any number of suites (each run: commit, date, label, the counts and\n"
      "every check's status, achieved degree, worst error / tolerance and observed order). Journal mode\n"
      "WAL with a busy timeout: CI jobs may record into one file at once. A file that is not a history\n"
      "database, a damaged or empty one, or one of a newer schema is refused (exit 2) and left as it is;\n"
      "an older schema is migrated in place. The schema: docs/formats.md, \"History\".");

  auto* record = with_db(cmd->add_subcommand("record", "Store a run (mfverify run --json) in the database (created when absent)"), o);
  record->add_option("results", o.results, "results file of the run (mfverify run --json)")->required();
  record->add_option("--commit", o.commit, "the commit the run was made on (any id: a git hash, a tag)")->required();
  record->add_option("--date", o.date, "the commit's date, ISO 8601 (default: now, UTC); the history's order");
  record->add_option("--label", o.label, "a name for the run (e.g. main, a branch); history compare finds runs by it");

  auto* show = with_db(cmd->add_subcommand("show", "Print the recorded runs, in the history's order"), o);
  show->add_option("--suite", o.suite, "only the runs of this suite");
  show->add_option("--last", o.last, "only the last N runs");

  auto* report = with_db(cmd->add_subcommand("report", "Write DIR/index.html with the trends over the recorded runs"), o);
  report->footer(
      "Plots (gnuplot, inlined SVG; each with its .gp script) of the check counts by status, the suite's\n"
      "time, the worst error / tolerance of each scheme's passing checks and the observed orders of its\n"
      "convergence checks; a table of the runs, each compared with the run before (as mfverify compare).");
  report->add_option("--out", o.out, "output directory")->required();
  report->add_option("--suite", o.suite, "the suite (needed when the database holds several)");
  report->add_option("--policy", o.policy, "the comparison's policy (TOML, default reference/compare.toml)");

  auto* compare = with_db(cmd->add_subcommand("compare", "mfverify compare on two recorded runs: BASE against HEAD"), o);
  compare->footer(
      "REF: #N (the run with id N, as history show lists), a label or a commit (the latest run of it), or the\n"
      "start of one commit's id (4 characters at least). Output and exit status as mfverify compare.");
  compare->add_option("--base", o.base, "the base run (e.g. main)")->required();
  compare->add_option("--head", o.head, "the head run (e.g. the branch)")->required();
  compare->add_option("--suite", o.suite, "look up the runs among this suite's only");
  add_compare_options(compare, o.markdown, o.drift, o.fail_on_drift, o.policy);
}

int history_command(const CLI::App& app, const HistoryArgs& o) {
  const auto* cmd = app.get_subcommand("history");
  if (cmd->got_subcommand("record")) {
    // Every input is read and checked before the database is opened (or created).
    const auto results = verify::read_results_file(o.results);
    if (!o.date.empty()) (void)verify::history::utc_of_iso_date(o.date);
    if (o.commit.empty()) throw InputError("option --commit: an id of the commit the run was made on, got an empty one");
    auto db = Database::open(o.db, Database::Access::record);
    const auto run = db.record(results, o.commit, o.date, o.label);
    std::printf("history: recorded run #%lld of suite '%s' (commit %s, %zu checks: %zu pass, %zu fail, %zu error, %zu skipped) in %s\n",
                static_cast<long long>(run.id), run.suite.c_str(), run.commit.c_str(), results.checks.size(), run.pass, run.fail,
                run.error, run.skipped, o.db.c_str());
    return exit_code::ok;
  }
  const auto db = Database::open(o.db, Database::Access::read);
  if (cmd->got_subcommand("show")) {
    auto runs = db.runs(o.suite);
    if (o.last && runs.size() > o.last) runs.erase(runs.begin(), runs.end() - static_cast<std::ptrdiff_t>(o.last));
    std::fputs(verify::history::runs_table(runs).c_str(), stdout);
    if (runs.empty()) std::printf("(no run recorded%s)\n", o.suite.empty() ? "" : (" of suite '" + o.suite + "'").c_str());
    return exit_code::ok;
  }
  if (cmd->got_subcommand("report")) {
    const auto policy = compare_policy(o.policy, "");
    const auto r = verify::history::write_history_report(db, o.out, o.suite, policy,
                                                         "mfverify history report --db " + verify::display_path(o.db) + " --out " +
                                                             verify::display_path(o.out) + (o.suite.empty() ? "" : " --suite " + o.suite));
    std::printf("history report: %zu runs, %zu plots in %s/index.html\n", r.runs, r.plots, o.out.c_str());
    return exit_code::ok;
  }
  // compare
  const auto policy = compare_policy(o.policy, o.drift);
  return report_comparison(db.results(db.resolve(o.base, o.suite)), db.results(db.resolve(o.head, o.suite)), policy, o.markdown,
                           o.fail_on_drift);
}

}  // namespace mfv::cli
