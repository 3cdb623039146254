// Recomputing Tables 1-4 of Yan & Xu (2015) with the reading of docs/seed.md.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/verify/references/published.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// One printed cell and what the library computes for it.
struct SeedCell {
  PublishedValue published;
  /// The computed value (for table 4, the one farthest from the printed value over the sweep).
  Real computed = 0;
  /// Table 4: the range of computed values over the (m, n) sweep of particles 8 and 10.
  Real sweep_min = 0, sweep_max = 0;
  int sweep_points = 1;
  bool match = false;
  bool tie = false;        ///< the computed value is an exact rounding tie at the printed precision
  std::string setup;       ///< how it was computed (layout, h, scheme, particle)
};

/// Recomputes every published cell; throws InputError for a cell it does not know how to
/// recompute (unknown table, row or column), so that nothing is skipped silently.
std::vector<SeedCell> reproduce_seed_tables(const std::vector<PublishedValue>& published);

/// The literal reading of Section 5.3.1 (particles 8 and 12 move): the range of the first-order
/// RDSPH value and derivative of particle 11 over the same sweep. Shows why Table 4 can only
/// be the other reading (particle 12 is on particle 11's side).
struct LiteralReading {
  Real value_min, value_max, derivative_min, derivative_max;
  int sweep_points;
};
LiteralReading table4_literal_reading();

/// Markdown report: every cell with printed text, computed value, difference, verdict.
std::string seed_tables_markdown(const std::vector<SeedCell>& cells);

}  // namespace mfv::verify
