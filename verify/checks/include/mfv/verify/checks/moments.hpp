// The moment check (the black-box view): the scheme's effective weights at `sample` particles per
// class, probed through evaluate() (a unit field at each stencil entry, unit prior gradients),
// must satisfy sum_j phi_j^a m_b(r_ij) = delta_ab for every |b| <= claim + 1 (at most 4), to
// round-off (docs/tolerances.md, "moments"). One result per (class, output).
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

template <int Dim>
std::vector<CheckResult> moments_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims, int sample,
                                       const Tolerance& tol);

/// The moment check of an in-process scheme (ExternalSpec::in_process): the same probes and
/// conditions, each probe one call of the scheme on the sampled particle's stencil (the particle
/// and its neighbours), whose value at the particle is the probed weight. Presumes what the
/// conditions do: a value at a particle depends on its neighbours only.
template <int Dim>
std::vector<CheckResult> in_process_moments_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                  const Claims<Dim>& claims, int sample, const Tolerance& tol);

}  // namespace mfv::verify
