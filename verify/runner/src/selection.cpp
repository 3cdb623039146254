#include "selection.hpp"

#include <algorithm>

namespace mfv::verify::detail {

bool filter_matches(const std::string& filter, const std::vector<std::string>& id, bool prefix_only) {
  const auto f = split_id(filter);
  if (!prefix_only && f.size() > id.size()) return false;
  for (std::size_t k = 0; k < std::min(f.size(), id.size()); ++k)
    if (!glob_matches(f[k], id[k])) return false;
  return true;
}

bool Selection::unit(const std::vector<std::string>& prefix) const {
  std::string joined;
  for (const auto& p : prefix) joined += (joined.empty() ? "" : "/") + p;
  if (!options.only.empty() &&
      std::none_of(options.only.begin(), options.only.end(), [&](const std::string& id) { return id.rfind(joined, 0) == 0; }))
    return false;
  if (options.filters.empty()) return true;
  return std::any_of(options.filters.begin(), options.filters.end(),
                     [&](const std::string& f) { return filter_matches(f, prefix, true); });
}

bool Selection::result(const std::string& id) const {
  if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), id) == options.only.end()) return false;
  const auto parts = split_id(id);
  return options.filters.empty() || std::any_of(options.filters.begin(), options.filters.end(),
                                                 [&](const std::string& f) { return filter_matches(f, parts, false); });
}

}  // namespace mfv::verify::detail
