// Outputs of a run: the console summary, JSON and JUnit XML.
#pragma once

#include "mfv/verify/runner/runner.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// The summary a reviewer reads: the reproduction matrix (scheme x dimension x class, achieved
/// degree per derivative order), one line per other check type, every failure with its message,
/// and the verdict with the wall time.
std::string console_summary(const RunResult& r);

/// Every check as JSON (with the run's provenance).
std::string results_json(const RunResult& r);

/// JUnit XML: one <testsuite> per check type, one <testcase> per check.
std::string results_junit(const RunResult& r);

/// The ids of the failed and errored checks of a previous results JSON (for --rerun-failed).
std::vector<std::string> failed_ids_from_json(const std::string& path);

}  // namespace mfv::verify
