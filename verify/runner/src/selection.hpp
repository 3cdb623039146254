// Internal to the runner: which units of work and which results the run's filters select.
#pragma once

#include "mfv/verify/runner/runner.hpp"

#include <string>
#include <vector>

namespace mfv::verify::detail {

/// Filters are globs per path component ('*' stays inside a component); a filter with fewer
/// components than the id selects the whole subtree: "reproduction/*/cubic" selects every
/// reproduction check with the cubic kernel. With prefix_only, only the id's first components
/// are known (a unit of work): the filter must agree with those it has.
bool filter_matches(const std::string& filter, const std::vector<std::string>& id, bool prefix_only);

struct Selection {
  const RunOptions& options;
  /// Whether a unit of work (the first components of the ids it produces) may produce a
  /// selected result.
  bool unit(const std::vector<std::string>& prefix) const;
  /// Whether a result is selected.
  bool result(const std::string& id) const;
};

}  // namespace mfv::verify::detail
