// The precision check: a built-in scheme's double paths against its long double, on the case's
// particles and a smooth non-polynomial field. Each path is the one a user reaches: the generic
// engine of `mfverify eval --precision double` (the set, the neighbour search, the stencils and
// the solves in double) and, for the schemes it computes (sph, shepard, cspm), the batch engine
// (mfv/batch/batch.hpp), at `sample` particles per class. The difference must stay within the
// round-off model of stored references with double's unit round-off; statuses must agree, but
// where the long double condition number reaches half of double's threshold (double may rightly
// be ill-conditioned there: the particle counts as not evaluated). One result per (path, class,
// output).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/geometry/interface.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <vector>

namespace mfv::verify {

/// `scheme` is the long double instantiation of a built-in; interface: the case's (for the
/// visibility filter of the double neighbour lists), or null.
template <int Dim>
std::vector<CheckResult> precision_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme,
                                         const geometry::Interface<Dim>* interface, int sample, const Tolerance& tol);

}  // namespace mfv::verify
