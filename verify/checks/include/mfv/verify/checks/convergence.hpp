// The convergence check: a refinement study (mfv/verify/studies/convergence.hpp) per
// (case, kernel, scheme) the check selects, judged per (class, output) by its observed order
// against the expected one.
#pragma once

#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/studies/convergence.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <vector>

namespace mfv::verify {

/// The studies of a suite's convergence checks: one per (case, kernel, scheme) they select,
/// leaving out schemes that lack the case's dimension or need a smoother kernel (added to
/// not_applicable as skipped results, when given). InputError for a selected case that is not a
/// lattice.
std::vector<StudySpec> convergence_studies(const Suite& suite, std::vector<CheckResult>* not_applicable = nullptr);

/// One check per (case, kernel, scheme, class, output) of a study: pass when the least-squares
/// order is within the band of the expected order.
std::vector<CheckResult> convergence_checks(const StudyResult& r);

}  // namespace mfv::verify
