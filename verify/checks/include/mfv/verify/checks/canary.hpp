// The canary check: a deliberately broken scheme (mfv/verify/schemes/canaries.hpp) runs through
// the reproduction check on the cases the check names; the canary passes only if that check
// caught the breakage somewhere.
#pragma once

#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/check_spec.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// The verdict ("canary/<scheme>") after the canary ran on `runs` (case, kernel) units and its
/// reproduction checks failed with the messages `caught`: pass when caught, fail when it ran and
/// was not caught, error when it ran nowhere.
CheckResult canary_verdict(const CanaryCheck& check, int runs, const std::vector<std::string>& caught);

}  // namespace mfv::verify
