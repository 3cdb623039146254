// Internal to the runner: the checks that run per (case, kernel, scheme), shared by run_suite and
// bless_references.
#pragma once

#include "selection.hpp"

#include "mfv/verify/references/reference_file.hpp"
#include "mfv/verify/runner/runner.hpp"

#include <map>
#include <string>
#include <vector>

namespace mfv::verify::detail {

/// What a run accumulates while it goes through the cases.
struct Context {
  const Suite& suite;
  const Selection& sel;
  RunResult& result;
  /// Reference entries computed, per reference file.
  std::map<std::string, std::vector<ReferenceEntry>> computed_refs;
  /// Per canary: the cases it ran on, and the failures the reproduction check found.
  std::map<std::string, int> canary_runs;
  std::map<std::string, std::vector<std::string>> canary_failures;
  std::map<std::string, int> dimension_of_case;
  bool particle_maps = false;  ///< RunOptions::particle_maps

  /// Adds the results of a unit that the filters select; an error of the unit itself (its id is
  /// the unit's) is always added.
  void add(const std::vector<CheckResult>& results, const std::string& unit);
};

/// Runs the per-case checks (reproduction, moments, same-as, reference values, decomposition,
/// canaries) of the suite's case `index`. A case that cannot be built (or a check on it that
/// meets bad input) gives one error result "case/<name>". Reads nothing of ctx that an earlier
/// case wrote, so cases may run apart (spread.hpp).
void run_case(Context& ctx, std::size_t index);

/// The distinct reference files of a suite, in the order of their first check.
std::vector<std::string> reference_files(const Suite& suite);

}  // namespace mfv::verify::detail
