// Any scheme by name on a particle set, as `mfverify eval`, `mfverify converge` and the studies see
// it: built-ins, canaries, plugin and C++ schemes evaluated particle by particle, an external
// scheme by one call of the subprocess protocol on the whole set.
#pragma once

#include "mfv/core/smoothing.hpp"
#include "mfv/core/types.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/schemes/scheme.hpp"

#include <string>

namespace mfv::verify {

/// The scheme's values and diagnostics at the request's targets. For an external scheme the
/// request's field goes out as the protocol's column f (its prior gradient, FIELD_x..., as f_x...
/// when the scheme reads one), n_neighbors and n_same_side are counted from the lists, and each
/// status is classified against cond_max like the built-ins'; a fallback cannot be asked of it.
/// `what` names the call in messages. InputError for an unknown scheme, one without this
/// dimension, a kernel not smooth enough, a missing field column or a failing external call.
template <int Dim>
Evaluation<Dim, Real> evaluate_scheme(const std::string& scheme, const ParticleSet<Dim, Real>& particles,
                                      const NeighborLists& neighbors, const Kernel& kernel, const Smoothing<Real>& h,
                                      const EvaluationRequest& request, Real cond_max, const std::string& what);

}  // namespace mfv::verify
