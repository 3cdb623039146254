// The outcome of one check, as every check type reports it and every output writes it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace mfv::verify {

enum class CheckStatus { pass, fail, error };
const char* to_string(CheckStatus s);

/// One check. Ids are paths: "reproduction/<case>/<kernel>/<scheme>/<class>/<derivative>",
/// "moments/...", "same-as/...", "reference/<case>/<kernel>/<scheme>",
/// "published/<file>/<table>/<row>/<quantity>/<column>", "canary/<scheme>", "kernels/<kernel>/<d>D/...",
/// "decomposition/<case>/<kernel>/<scheme>/<class>", "convergence/<case>/<kernel>/<scheme>/<class>/<derivative>".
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
  std::string message;
};

/// A check that could not run (bad input met while running it).
CheckResult error_result(const std::string& id, const std::string& type, const std::string& message);

/// The id of a (case, kernel, scheme) unit of a check type: "<type>/<case>/<kernel>/<scheme>".
std::string unit_id(const std::string& type, const std::string& case_name, const std::string& kernel, const std::string& scheme);

/// The components of a check id ("reproduction/1d-uniform/cubic/..." -> "reproduction", ...).
std::vector<std::string> split_id(const std::string& id);

}  // namespace mfv::verify
