// Outputs of a run: the console summary, JSON and JUnit XML.
#pragma once

#include "mfv/verify/runner/runner.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// The summary a reviewer reads: the reproduction matrix (scheme x dimension x class, achieved
/// degree per derivative order), one line per other check type, every failure with its message,
/// and the verdict with the wall time. Without the wall time (with_time false), the summary of a
/// deterministic run is the same text on every run and machine (committed reports).
std::string console_summary(const RunResult& r, bool with_time = true);

/// Every check as JSON (with the run's provenance).
std::string results_json(const RunResult& r);

/// JUnit XML: one <testsuite> per check type, one <testcase> per check.
std::string results_junit(const RunResult& r);

/// A path relative to the working directory when it lies below it, else as given (what reports
/// print, so that they do not name the machine's directories).
std::string display_path(const std::string& path);

/// One check of a results file, as it is read back.
struct StoredCheck {
  std::string id, type, status;
  std::string scheme;                   ///< empty for checks of no one scheme
  bool fails_the_run = false;           ///< a skip that failed the run
  std::optional<int> claimed, achieved;  ///< reproduction and moments
  double worst_ratio = 0;               ///< worst error / tolerance (0 where the file has none)
  std::optional<double> observed_order;  ///< convergence (results format 3)
  std::string message;
  bool failing() const { return status == "fail" || status == "error" || (status == "skipped" && fails_the_run); }
};

/// A results file (mfverify run --json) read back: formats mfverify-results-1 to -3.
struct ResultsFile {
  std::string path, suite, suite_sha256;
  int format = 0;  ///< 1, 2 or 3
  std::vector<StoredCheck> checks;  ///< in run order
  std::optional<double> seconds;    ///< the run's wall time
  std::string mfverify_version, tolerances_sha256, compiler;  ///< empty where the format has none
  std::string machine;  ///< "system arch, cpu, N threads" (format 3), else empty
};

/// The results format results_json writes, the newest read_results_file reads.
inline constexpr int kResultsFormat = 3;

/// Reads a results file. InputError naming the file: missing or unreadable, not JSON, not a
/// results file, a format newer than kResultsFormat (saying which this build reads), a check
/// without string id and status, or an id twice.
ResultsFile read_results_file(const std::string& path);

/// The same of a results file's text (results_json's output, for one); `path` names it in
/// messages and in the result.
ResultsFile parse_results_text(const std::string& text, const std::string& path);

/// The ids of the failed and errored checks of a previous results file (for --rerun-failed),
/// and of the skipped ones that failed the run (read_results_file, and its refusals).
std::vector<std::string> failed_ids_from_json(const std::string& path);

}  // namespace mfv::verify
