// Convergence reports: the suite's convergence checks as studies, plotted and tabulated.
#pragma once

#include "mfv/verify/convergence.hpp"
#include "mfv/verify/runner.hpp"
#include "mfv/verify/suite.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// The studies of a suite's convergence checks: one per (case, kernel, scheme) they select.
std::vector<StudySpec> convergence_studies(const Suite& suite);

/// One check per (case, kernel, scheme, class, output) of a study: pass when the least-squares
/// order is within the band of the expected order.
std::vector<CheckResult> convergence_checks(const StudyResult& r);

/// A progress bar on standard error: "[2/5] 263169 particles [#####-----] 50%".
Progress progress_bar();

struct ConvergenceSummary {
  std::string text;            ///< what was written, one line per study
  bool all_within_band = true;
  std::vector<std::string> files;
};

/// Runs the studies and writes out_dir/index.md, index.html (SVGs inlined) and per study the
/// log-log plots (one per class: L2 error against h per output with the expected slope), their
/// data and the tables.
ConvergenceSummary write_convergence_report(const Suite& suite, const std::string& out_dir, bool show_progress);

}  // namespace mfv::verify
