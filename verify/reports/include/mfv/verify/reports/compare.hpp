// What changed between two runs of one suite (mfverify compare): checks matched by id, every
// kind of change listed, an exit code that says whether anything got worse.
//
//   newly failing    a check that fails (or errors, or is skipped and fails the run) in HEAD and
//                    did not in BASE, or that is new in HEAD and fails           -> worse
//   degree lowered   reproduction and moments: a lower achieved degree            -> worse
//   newly passing, degree raised, added, removed                                  -> listed
//   drift            passing in both, worst error / tolerance grown by more than the drift
//                    factor, counted from the floor (ratios below it are round-off's noise)
//   order moved      convergence: observed order moved by more than order_shift  -> listed
// Drift and moved orders fail the comparison only when asked (fail_on_drift).
#pragma once

#include "mfv/verify/reports/results.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// The comparison's policy (reference/compare.toml).
struct ComparePolicy {
  double drift = 10;          ///< a passing check's worst error / tolerance grown by more than this factor
  double drift_floor = 1e-3;  ///< ratios below it count as the floor
  double order_shift = 0.1;   ///< observed orders moved by more than this
  std::string source;         ///< the file it was read from
};

/// Reads a policy file: a [compare] table with drift, drift_floor and order_shift (each a
/// positive number; drift > 1), every entry with a rationale. InputError naming file and key.
ComparePolicy read_compare_policy(const std::string& path);

struct Change {
  enum class Kind { newly_failing, degree_lowered, drift, order_moved, newly_passing, degree_raised, added, removed };
  Kind kind;
  std::string id, base, head;  ///< what each run says (status, degree, ratio, order)
};
const char* to_string(Change::Kind k);

struct Comparison {
  std::vector<Change> changes;  ///< grouped by kind (the order above), each group by id
  std::size_t matched = 0;      ///< checks in both
  std::vector<std::string> notes;  ///< e.g. the suite file changed, orders not compared
  bool worse() const;           ///< any newly failing or degree lowered
  bool drifted() const;         ///< any drift or order moved
};

/// BASE against HEAD. InputError when they are runs of different suites.
Comparison compare_results(const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy);

/// The verdict with the counts by kind, e.g. "WORSE (2 newly failing, 1 drift)": the last line
/// of the console report after "COMPARE: ".
std::string comparison_summary(const Comparison& c);

/// The console report and the Markdown one (a CI job summary or a pull-request comment).
std::string comparison_text(const Comparison& c, const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy);
std::string comparison_markdown(const Comparison& c, const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy);

}  // namespace mfv::verify
