// The outcome of one check, as every check type reports it and every output writes it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// pass and fail are verdicts; error: the check could not run because of bad input met while
/// running it; skipped: the check was not run, for the reason its message gives (Skip says which
/// kind of reason).
enum class CheckStatus { pass, fail, error, skipped };
const char* to_string(CheckStatus s);

/// Why a check was skipped. not_applicable: it does not apply (the scheme has no such dimension,
/// or needs a smoother kernel than the case's): never a failure. cannot_run: it applies, but the
/// harness cannot run it for this kind of scheme (a subprocess scheme's moment check, a crack's
/// neighbour lists in the subprocess protocol, ...): a failure under the default skip policy
/// when the suite itself names the scheme (mfv/verify/runner/runner.hpp, SkipPolicy).
/// inconclusive: a convergence study ran, but its order lies outside the band while its pairwise
/// orders have not settled (refine_verdict, mfv/verify/studies/convergence.hpp): no verdict,
/// never a failure; the message gives the evidence and the levels it would take.
enum class Skip { none, not_applicable, cannot_run, inconclusive };
const char* to_string(Skip s);

/// One check. Ids are paths: "reproduction/<case>/<kernel>/<scheme>/<class>/<derivative>",
/// "moments/...", "same-as/...", "reference/<case>/<kernel>/<scheme>",
/// "published/<file>/<table>/<row>/<quantity>/<column>", "canary/<scheme>", "kernels/<kernel>/<d>D/...",
/// "decomposition/<case>/<kernel>/<scheme>/<class>", "convergence/<case>/<kernel>/<scheme>/<class>/<derivative>",
/// "precision/<case>/<kernel>/<scheme>/<path>/<class>/<derivative>", "neighbors/<case>/<kernel>/<precision>",
/// "conditioning/<engine>/<target>", "sides/<case>".
/// A convergence check's numbers, kept for comparisons between runs: its orders and, per level,
/// the norms of its class and output.
struct ConvergenceNumbers {
  double observed = 0, observed_linf = 0;  ///< least-squares orders (L2, Linf); NaN where none was fitted
  double expected = 0, band = 0;
  bool two_sided = true;
  std::vector<double> pairwise;  ///< L2 orders between consecutive levels (NaN where not computable)
  struct Level {
    double dx = 0, h = 0, l2 = 0, linf = 0;
    std::size_t particles = 0;
  };
  std::vector<Level> levels;
};

struct CheckResult {
  std::string id, type, case_name, kernel, scheme, particle_class, derivative;
  int dimension = 0;
  /// Polynomial degree claimed and achieved (-1: none); meaningful for reproduction and moments.
  int claimed = -1, achieved = -1;
  bool achieved_is_lower_bound = false;  ///< every tested degree passed ("achieved or more")
  bool better = false;                   ///< achieved > claimed: reported, not failed
  CheckStatus status = CheckStatus::pass;
  double worst_ratio = 0;  ///< largest error / tolerance among the claimed degrees
  std::size_t n_particles = 0, n_not_evaluated = 0;
  std::string message;  ///< the failure, or for a passing check what was measured, or why it was skipped
  Skip skip = Skip::none;            ///< with status skipped
  bool scheme_named_by_suite = false;  ///< the scheme is one of the suite's own (not added from outside)
  bool user = false;                 ///< a check of a user's scheme (plugin, C++, external), not a library self-check
  std::optional<ConvergenceNumbers> convergence;  ///< convergence checks
};

/// A check that could not run (bad input met while running it).
CheckResult error_result(const std::string& id, const std::string& type, const std::string& message);

/// A check that was not run, and why.
CheckResult skipped_result(const std::string& id, const std::string& type, Skip why, const std::string& reason);

/// The id of a (case, kernel, scheme) unit of a check type: "<type>/<case>/<kernel>/<scheme>".
std::string unit_id(const std::string& type, const std::string& case_name, const std::string& kernel, const std::string& scheme);

/// The components of a check id ("reproduction/1d-uniform/cubic/..." -> "reproduction", ...).
std::vector<std::string> split_id(const std::string& id);

}  // namespace mfv::verify
