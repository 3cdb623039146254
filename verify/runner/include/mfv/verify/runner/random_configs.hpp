// No false alarms: the suite's reproduction and moment checks on many seeded random
// configurations (dimension, particle count, spacing, perturbation, grading, kernel, support,
// interface), which the correct schemes must all pass (`mfverify random`, docs/suites.md).
#pragma once

#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mfv::verify {

/// `count` random cases "random-00000", ... drawn from SplitMix64(seed), each with one kernel;
/// the schemes given (default: every built-in), the checks reproduction and moments, the
/// tolerances of `tolerances`. The same seed gives the same cases on every platform.
Suite random_suite(std::size_t count, std::uint64_t seed, const std::vector<std::string>& schemes, const TolerancePolicy& tolerances);

/// One line per case: its parameters (for the report of a failure).
std::string describe_case(const CaseSpec& c);

}  // namespace mfv::verify
