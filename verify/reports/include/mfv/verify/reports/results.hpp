// Outputs of a run: the console summary, JSON and JUnit XML.
#pragma once

#include "mfv/verify/runner/runner.hpp"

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

/// The ids of the failed and errored checks of a previous results JSON (for --rerun-failed), and
/// of the skipped ones that failed the run; formats mfverify-results-1 and -2.
std::vector<std::string> failed_ids_from_json(const std::string& path);

}  // namespace mfv::verify
