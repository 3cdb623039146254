#include "commands.hpp"

#include "mfv/core/format.hpp"
#include "mfv/verify/seed/seed_tables.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace mfv::cli {

void register_seed_tables(CLI::App& app, SeedTablesArgs& o) {
  auto* cmd = app.add_subcommand("seed-tables", "Recompute Tables 1-4 of Yan & Xu (2015) and compare with the printed values");
  cmd->footer(
      "Recompute every printed cell of Tables 1-4 of Yan & Xu (2015) and compare it with the\n"
      "published value at the printed precision. Exits 1 if any cell does not match.");
  o.published = data_path("reference/published/yan-xu-2015-tables.csv");
  cmd->add_option("--published", o.published, "published values (CSV)")->capture_default_str();
  cmd->add_option("--report", o.report, "also write a Markdown report to FILE (atomically)");
}

int seed_tables_command(const SeedTablesArgs& o) {
  const auto cells = verify::reproduce_seed_tables(verify::load_published(o.published));
  std::size_t n_match = 0;
  std::string table = fmt::format("{:<5} {:<10} {:<10} {:<7} {:>10} {:>24} {}\n", "table", "row", "quantity",
                                  "column", "printed", "computed", "verdict");
  for (const auto& c : cells) {
    const auto& p = c.published;
    n_match += c.match;
    std::string computed = format_significant(c.computed, 18);
    if (c.sweep_points > 1)
      computed = fmt::format("{}..{}", format_significant(c.sweep_min, 9), format_significant(c.sweep_max, 9));
    table += fmt::format("{:<5} {:<10} {:<10} {:<7} {:>10} {:>24} {}{}\n", p.table, p.row, p.quantity, p.column,
                         p.text, computed, c.match ? "match" : "MISMATCH", c.tie ? " (tie)" : "");
  }
  std::fputs(table.c_str(), stdout);
  std::printf("%zu of %zu printed cells reproduced at the printed precision\n", n_match, cells.size());
  if (!o.report.empty()) write_output(o.report, verify::seed_tables_markdown(cells));
  return n_match == cells.size() ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
