// Tables 1-4 of Yan & Xu (2015): every printed cell recomputed and compared at the printed
// precision; the comparison itself is tested (it must catch a wrong value and refuse a cell it
// cannot recompute).
#define BOOST_TEST_MODULE seed_tables
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/verify/seed/seed_tables.hpp"

#include <cstdio>
#include <filesystem>

namespace {
const std::string kPublished = mfv::test::source_path("reference/published/yan-xu-2015-tables.csv");

std::string temp_file(const std::string& name, const std::string& content) {
  const auto path = (std::filesystem::temp_directory_path() / ("mfv_test_" + name)).string();
  mfv::write_file_atomically(path, content);
  return path;
}
}  // namespace

BOOST_AUTO_TEST_CASE(every_printed_cell_is_reproduced) {
  const auto published = mfv::verify::load_published(kPublished);
  BOOST_TEST(published.size() == 78u);
  const auto cells = mfv::verify::reproduce_seed_tables(published);
  std::size_t ties = 0;
  for (const auto& c : cells) {
    BOOST_TEST_CONTEXT("table " << c.published.table << " " << c.published.row << " " << c.published.quantity << " "
                                << c.published.column << ": printed " << c.published.text << ", computed "
                                << c.computed << " (" << c.setup << ")")
    BOOST_TEST(c.match);
    ties += c.tie;
  }
  // Exactly one cell is a rounding tie: Table 1, first-order RDSPH, cubic value 2535.25.
  BOOST_TEST(ties == 1u);
  for (const auto& c : cells)
    if (c.tie) {
      BOOST_TEST(c.published.text == "2535.3");
      BOOST_TEST(std::fabs(c.computed - 2535.25L) < 1e-14L);
    }
}

// Where the paper prints the exact value, the second-order RDSPH result is exact to round-off,
// not merely to the printed digits (eq. 30: 231 and 32 at particle 11).
BOOST_AUTO_TEST_CASE(second_order_values_are_exact_to_round_off) {
  const auto cells = mfv::verify::reproduce_seed_tables(mfv::verify::load_published(kPublished));
  const long double eps = std::numeric_limits<long double>::epsilon();
  for (const auto& c : cells)
    if (c.published.table == 1 && c.published.row == "quadratic" && c.published.column == "rdsph2")
      BOOST_TEST(std::fabs(c.computed - c.published.value) <= 1e3L * eps * c.published.value);
}

// Table 4 read literally (particles 8 and 12 move) would not give one value: the recorded
// interpretation is the one under which the printed table holds.
BOOST_AUTO_TEST_CASE(table4_literal_reading_varies) {
  const auto lit = mfv::verify::table4_literal_reading();
  BOOST_TEST(lit.sweep_points == 45);
  BOOST_TEST(lit.value_max - lit.value_min > 0.01L);  // printed: 230.875, half unit 5e-4
  BOOST_TEST(lit.derivative_max - lit.derivative_min > 0.1L);
}

// The comparison catches a printed value that the code does not reproduce...
BOOST_AUTO_TEST_CASE(a_wrong_printed_value_is_a_mismatch) {
  auto published = mfv::verify::load_published(kPublished);
  published.resize(1);  // table 1, linear, function, dsph: 16.3115
  BOOST_TEST(published[0].text == "16.3115");
  published[0].value = 16.3116L;
  published[0].text = "16.3116";
  const auto cells = mfv::verify::reproduce_seed_tables(published);
  BOOST_TEST(!cells[0].match);
  BOOST_TEST(mfv::verify::seed_tables_markdown(cells).find("**MISMATCH**") != std::string::npos);
}

// ...and refuses a cell it cannot recompute instead of skipping it.
BOOST_AUTO_TEST_CASE(unknown_cells_are_errors) {
  const std::string header = "table,row,quantity,column,decimals,text,note\n";
  const auto refused = [&](const std::string& row, const std::string& what) {
    const auto path = temp_file("cells.csv", header + row);
    try {
      mfv::verify::reproduce_seed_tables(mfv::verify::load_published(path));
    } catch (const mfv::InputError& e) {
      BOOST_TEST_CONTEXT(e.what()) BOOST_TEST(std::string(e.what()).find(what) != std::string::npos);
      std::remove(path.c_str());
      return;
    }
    BOOST_ERROR("accepted: " << row);
  };
  refused("1,linear,function,cspm,0,16,\n", "cells.csv:2: column 'column': unknown column 'cspm'");
  refused("5,linear,function,dsph,0,16,\n", "no recomputation for table 5");
  refused("1,quartic,function,dsph,0,16,\n", "unknown row 'quartic'");
  refused("3,20,function,dsph,0,16,\n", "table 3 rows are particles 7..14");
  refused("1,linear,function,dsph,2,16.3,\n", "the text '16.3' has 1 decimals, the decimals column says 2");
  refused("1,linear,value,dsph,0,16,\n", "expected 'function' or 'derivative'");
  refused("1,linear,function,dsph,0,abc,\n", "not a number: 'abc'");
}
