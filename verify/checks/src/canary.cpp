#include "mfv/verify/checks/canary.hpp"

#include <fmt/format.h>

namespace mfv::verify {

CheckResult canary_verdict(const CanaryCheck& check, int runs, const std::vector<std::string>& caught) {
  CheckResult r;
  r.type = "canary";
  r.scheme = check.canary;
  r.id = "canary/" + check.canary;
  if (runs == 0) {
    r.status = CheckStatus::error;
    r.message = "the canary ran on no case (check its cases and kernels)";
  } else if (caught.empty()) {
    r.status = CheckStatus::fail;
    r.message = "the broken scheme " + check.canary + " was NOT caught by the reproduction check";
  } else {
    r.message = fmt::format("caught ({} failing checks), e.g. {}", caught.size(), caught.front());
  }
  return r;
}

}  // namespace mfv::verify
