#include "mfv/verify/checks/published.hpp"

#include "mfv/core/format.hpp"
#include "mfv/verify/references/published.hpp"
#include "mfv/verify/seed/seed_tables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

namespace mfv::verify {

std::vector<CheckResult> published_checks(const PublishedCheck& check) {
  const std::string stem = std::filesystem::path(check.file).stem().string();
  std::vector<CheckResult> out;
  for (const auto& c : reproduce_seed_tables(load_published(check.file))) {
    const auto& p = c.published;
    CheckResult r;
    r.type = "published";
    r.id = fmt::format("published/{}/table{}/{}/{}/{}", stem, p.table, p.row, p.quantity, p.column);
    r.scheme = p.column;
    r.status = c.match ? CheckStatus::pass : CheckStatus::fail;
    r.worst_ratio = static_cast<double>(std::fabs(c.computed - p.value) / half_unit(p));
    r.message = fmt::format("printed {}, computed {}{}", p.text, format_roundtrip(c.computed), c.tie ? " (an exact rounding tie)" : "");
    out.push_back(r);
  }
  return out;
}

}  // namespace mfv::verify
