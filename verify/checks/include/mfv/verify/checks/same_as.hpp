// The same-as check: a loaded scheme that claims to equal a built-in gets the built-in's values,
// to round-off, on a smooth non-polynomial field (a consistent but different operator passes the
// reproduction check and fails this one). One result per (class, output).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// The field: f(x) = sin(1.3 u_0 + 0.4) + cos(0.9 u_1 - 0.2) + exp(0.5 u_2), u = (x - centre) / L
/// (L the half-extent of the case). ext: the scheme runs as a subprocess (one call), else in
/// process. InputError when the built-in lacks one of the scheme's outputs.
template <int Dim>
std::vector<CheckResult> same_as_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec* ext,
                                       const std::string& builtin_name, const Tolerance& tol);

}  // namespace mfv::verify
