// Published values (numbers printed in papers), stored as printed and compared at the printed
// precision (docs/seed.md).
#pragma once

#include "mfv/core/types.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// One printed table cell.
struct PublishedValue {
  std::string source;  ///< file it was read from
  long line = 0;       ///< line in that file
  int table = 0;
  std::string row;       ///< e.g. "quadratic" or "13" (a particle number)
  std::string quantity;  ///< "function" or "derivative" (the paper's words)
  std::string column;    ///< scheme column: dsph, rdsph1, rdsph2, exact
  int decimals = 0;      ///< digits printed after the decimal point
  std::string text;      ///< the cell as printed
  std::string note;      ///< how the cell was read (OCR repairs)
  Real value = 0; ///< text parsed
};

/// Reads a CSV with columns table,row,quantity,column,decimals,text,note ('#' comments). The
/// decimals column must agree with the text (e.g. "33.5000" has 4). Throws InputError naming
/// the file, line and column.
std::vector<PublishedValue> load_published(const std::string& path);

/// Half a unit in the last printed digit: 0.5 * 10^-decimals.
Real half_unit(const PublishedValue& p);

/// Whether a computed value agrees with the printed one at the printed precision:
/// |computed - printed| <= half_unit + 64 eps |printed|. The round-off margin lets an exact
/// rounding tie (e.g. 2535.25 printed as 2535.3) match whichever side of the tie the floating-
/// point result lands on.
bool matches_printed(Real computed, const PublishedValue& p);

/// True when the computed value sits on a rounding tie of the printed precision.
bool is_rounding_tie(Real computed, const PublishedValue& p);

}  // namespace mfv::verify
