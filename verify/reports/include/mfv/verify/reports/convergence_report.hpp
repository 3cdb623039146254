// Convergence reports: the suite's convergence checks as studies, plotted and tabulated.
#pragma once

#include "mfv/verify/checks/convergence.hpp"
#include "mfv/verify/studies/convergence.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

struct ConvergenceSummary {
  std::string text;            ///< what was written, one line per study
  bool all_within_band = true;
  std::vector<std::string> files;
};

/// Runs the studies and writes out_dir/index.md, index.html (SVGs inlined) and per study the
/// log-log plots (one per class: L2 error against h per output with the expected slope), their
/// data and the tables (Markdown, and HTML tables in the page). `command`, when given, is the
/// command that regenerates the report, named in it.
ConvergenceSummary write_convergence_report(const Suite& suite, const std::string& out_dir, bool show_progress,
                                            const std::string& command = "");

/// A study as JSON (`converge --json`, format "mfverify-converge-1"): the spec, per level the
/// particles, dx, h, counted bytes and the norms per class and output, per class and output the
/// orders and the verdict, `passed`; every number as it was computed (doubles to round trip, NaN
/// as null). Times only under "seconds", so that the file is the same bytes for any number of
/// ranks and threads.
std::string study_json(const StudyResult& r, bool passed);

}  // namespace mfv::verify
