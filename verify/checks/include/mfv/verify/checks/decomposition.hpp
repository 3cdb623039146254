// The decomposition check (Quinlan, Basa & Lastiwka 2006): at `sample` particles per class of a
// lattice case, the total error of the scheme on the check's field split into the smoothing error
// (continuous form by quadrature - exact) and the discretisation error (discrete - continuous).
// Where the scheme claims the field's degree both must vanish (1e-8 on h^|a| D^a f, which covers
// the quadrature's tolerance and round-off); elsewhere the largest of each is reported.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/claims.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/check_spec.hpp"

#include <vector>

namespace mfv::verify {

/// One result per class ("decomposition/<case>/<kernel>/<scheme>/<class>"); one error result
/// for the unit when the case is not a lattice.
template <int Dim>
std::vector<CheckResult> decomposition_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims,
                                             const DecompositionCheck& check);

}  // namespace mfv::verify
