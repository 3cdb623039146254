#include "spread.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/references/reference_file.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <set>

namespace mfv::verify {

std::string bless_references(const Suite& suite, const RunOptions& options, bool dry_run) {
  using namespace detail;
  RunResult result;
  const Selection sel{options};
  Context ctx{suite, sel, result, {}, {}, {}, {}, false};
  run_cases(ctx, serial_ranks());
  std::string report;
  for (const auto& r : result.checks)
    if (r.status == CheckStatus::error) throw InputError(r.id + ": " + r.message);
  for (const auto& file : reference_files(suite)) {
    const auto it = ctx.computed_refs.find(file);
    if (it == ctx.computed_refs.end()) continue;
    ReferenceFile fresh = make_reference_file(it->second, suite);
    std::optional<ReferenceFile> old;
    std::error_code ec;
    if (std::filesystem::exists(file, ec)) {
      try {
        old = read_reference_file(file);
      } catch (const InputError& e) {
        report += std::string("previous file unreadable (") + e.what() + "), replacing it\n";
      }
    }
    // Keep entries of units not selected this time.
    if (old && (!options.filters.empty() || !options.only.empty())) {
      std::set<std::string> ids;
      for (const auto& e : fresh.entries) ids.insert(e.id);
      for (const auto& e : old->entries)
        if (!ids.count(e.id) && !sel.result(reference_unit_of(e.id))) fresh.entries.push_back(e);
      std::sort(fresh.entries.begin(), fresh.entries.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    }
    const auto diff = diff_reference_files(old, fresh, file);
    report += diff.text;
    if (!diff.changed) report += "  (nothing changed: file left as it is)\n";
    else if (!dry_run) write_reference_file(file, fresh);
  }
  return report;
}

}  // namespace mfv::verify
