// The kernel check: normalisations and moments confirmed by quadrature, never trusted because
// printed.
#pragma once

#include "mfv/verify/checks/result.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// For every kernel matching the globs and d = 1, 2, 3: the integral of W (1) and the per-axis
/// second moment by GSL quadrature of the library's profile, against the 50-digit twin's value
/// (its own profile, Gauss-Legendre, its own constant), within 1e-13 relative; for the cubic also
/// the closed forms of docs/mathematics.md (second moments 1/3, 31/98, 3/10; half-line moments).
std::vector<CheckResult> kernel_checks(const std::vector<std::string>& kernel_globs);

}  // namespace mfv::verify
