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

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// One check of a results file, as compare reads it.
struct StoredCheck {
  std::string id, type, status;
  bool fails_the_run = false;           ///< a skip that failed the run
  std::optional<int> claimed, achieved;  ///< reproduction and moments
  double worst_ratio = 0;               ///< worst error / tolerance (0 where the file has none)
  std::optional<double> observed_order;  ///< convergence (results format 3)
  std::string message;
  bool failing() const { return status == "fail" || status == "error" || (status == "skipped" && fails_the_run); }
};

/// A results file (mfverify run --json): formats mfverify-results-1 to -3.
struct ResultsFile {
  std::string path, suite, suite_sha256;
  int format = 0;  ///< 1, 2 or 3
  std::vector<StoredCheck> checks;  ///< in run order
};

/// The newest results format this build writes and reads.
inline constexpr int kResultsFormat = 3;

/// Reads a results file. InputError naming the file: missing or unreadable, not JSON, not a
/// results file, a format newer than kResultsFormat (saying which this build reads), a check
/// without string id and status, or an id twice.
ResultsFile read_results_file(const std::string& path);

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

/// The console report and the Markdown one (a CI job summary or a pull-request comment).
std::string comparison_text(const Comparison& c, const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy);
std::string comparison_markdown(const Comparison& c, const ResultsFile& base, const ResultsFile& head, const ComparePolicy& policy);

}  // namespace mfv::verify
