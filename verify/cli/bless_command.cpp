#include "commands.hpp"

#include "mfv/verify/runner/runner.hpp"

#include <cstdio>

namespace mfv::cli {

void register_bless(CLI::App& app, BlessArgs& o) {
  o.suite = data_path("verify/suites/default.toml");
  auto* bless = app.add_subcommand("bless", "Recompute and write the stored references of a suite, printing the diff");
  bless->footer(
      "The only way reference files are written: recomputes every value of the suite's reference\n"
      "checks, prints what changed against the previous file (added, removed, changed values with\n"
      "their difference and tolerance), and writes the file atomically. A changed reference is a\n"
      "reviewed change: commit it with the diff in the message. Your own schemes (--plugin,\n"
      "--external) get their references written when the suite names them in [[scheme]].");
  bless->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  bless->add_option("--filter", o.filters, "re-bless only the references whose id matches GLOB");
  bless->add_flag("--dry-run", o.dry_run, "print the diff, write nothing");
  add_scheme_options(bless, o.schemes);
}

int bless_command(const BlessArgs& o) {
  const auto added = load_schemes(o.schemes);
  auto suite = verify::load_suite(o.suite);
  if (!added.empty()) verify::adopt_schemes(suite, added, true);
  verify::RunOptions options;
  options.filters = o.filters;
  std::fputs(verify::bless_references(suite, options, o.dry_run).c_str(), stdout);
  if (o.dry_run) std::puts("(dry run: nothing written)");
  return exit_code::ok;
}

}  // namespace mfv::cli
