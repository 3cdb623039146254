// Deliberately broken schemes. The suite's canary check runs one of them through the same
// reproduction check as the built-ins and passes only if the breakage is caught.
#pragma once

#include "mfv/schemes/scheme.hpp"

#include <memory>
#include <string>
#include <vector>

namespace mfv::verify {

/// Names of the canaries:
///   rdsph2-all-neighbours  rsph2 (all of N(i)) presented as rdsph2 (claims degree 2 on each side)
///   cspm-sign-flip         cspm with the sign of its gradient flipped
///   rsph2-no-cross-term    rsph2 in which the mixed second derivative d_xy is dropped from the
///                          Taylor basis (2D and 3D; the system is solved in the remaining basis)
///   sph-sym-own-volume     sph-sym with the particle's own volume for its neighbour's
///   cspm-h-slip            cspm whose gradient sum normalises the kernel at h_i where the pair
///                          kernel has h_j (per-particle h only; with one h it is cspm)
std::vector<std::string> canary_names();

/// A canary by name; nullptr if the name is not a canary.
template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_canary(const std::string& name);

}  // namespace mfv::verify
