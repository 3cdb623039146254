// The reproduction check: the scheme applied to every test monomial m_b(x - centre) restricted
// to one side, |b| <= claim + 1 (at most 4), against the exact derivatives of that field, at
// every particle; one result per (class, output): the achieved degree against the claim. Exact
// means within the round-off tolerance (docs/tolerances.md, "reproduction").
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/claims.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <vector>

namespace mfv::verify {

/// From the scheme's effective weights (built-in, canary and plugin schemes): one weight
/// computation per particle serves every test field.
template <int Dim>
std::vector<CheckResult> reproduction_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims,
                                            const Tolerance& tol);

/// For an external scheme: one subprocess call per test field (monomial and side), the calls run
/// concurrently. InputError for a call that fails (the first in call order).
template <int Dim>
std::vector<CheckResult> external_reproduction_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                     const Claims<Dim>& claims, const Tolerance& tol);

}  // namespace mfv::verify
