// Detection power: run a suite on every scheme of a plugin of deliberately broken schemes
// (mutants) and on their unmutated twins, and report which checks flagged each.
#pragma once

#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <map>
#include <string>
#include <vector>

namespace mfv::verify {

struct MutantOutcome {
  std::string scheme, same_as;
  bool twin = false;     ///< an unmutated twin (must pass: a failure is a false alarm)
  bool flagged = false;  ///< some check failed or could not run
  std::size_t n_checks = 0;
  std::map<std::string, std::size_t> failing_by_type;  ///< check type -> failing checks
  std::string first_failure;                           ///< message of the first failing check
  double same_as_worst = 0;                            ///< largest err / tol of the same-as checks
};

struct MutantSummary {
  std::vector<MutantOutcome> outcomes;
  std::size_t mutants = 0, killed = 0, twins = 0, false_alarms = 0;
  /// Survivors that do not claim equality with a built-in: nothing shows them equivalent.
  std::size_t unexplained = 0;
  double seconds = 0;
};

/// Runs the suite's reproduction, moment and same-as checks on each scheme (each alone, as
/// `mfverify run --plugin` does). Schemes whose name matches twin_glob are the unmutated twins.
MutantSummary run_mutants(const Suite& suite, const std::vector<std::string>& schemes, const std::string& twin_glob,
                          const RunOptions& options);

/// The table printed by `mfverify mutants`: verdict and the checks that caught each mutant, the
/// kill rate, the survivors with what shows them equivalent, and the false alarms.
std::string mutants_report(const MutantSummary& s);

/// 0: every mutant killed or shown equivalent (a survivor that passes same-as everywhere is
/// equivalent on this suite) and no false alarm; 1 otherwise.
int mutants_exit_code(const MutantSummary& s);

}  // namespace mfv::verify
