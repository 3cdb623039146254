// The published check: every cell of a published-values file (numbers printed in a paper, stored
// as printed) recomputed by the library and compared at the printed precision.
#pragma once

#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/check_spec.hpp"

#include <vector>

namespace mfv::verify {

/// One result per cell ("published/<file stem>/table<T>/<row>/<quantity>/<column>"), worst ratio
/// |computed - printed| / half a unit of the last printed digit. InputError for an unreadable file
/// or a cell the library does not know how to recompute.
std::vector<CheckResult> published_checks(const PublishedCheck& check);

}  // namespace mfv::verify
