// The neighbour self-check: the cell-list search every check runs on (find_neighbors) and the
// search for target particles (find_neighbors_of) against the O(N^2) brute-force twin, list by
// list, in content and in order (ascending, every particle its own neighbour), in long double and
// in double (the particles rounded to double, as `mfverify eval --precision double` reads them).
// One result per precision.
#pragma once

#include "mfv/core/smoothing.hpp"
#include "mfv/core/types.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/verify/checks/result.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// The searches at `radius` on the case's particles, or with `radii` (per-particle h: kappa h_j)
/// the variable-radius searches in `mode`; ids "neighbors/<case>/<kernel>/<precision>".
template <int Dim>
std::vector<CheckResult> neighbors_check(const std::string& case_name, const std::string& kernel,
                                         const ParticleSet<Dim, Real>& particles, Real radius,
                                         const std::vector<Real>* radii = nullptr, HMode mode = HMode::gather);

}  // namespace mfv::verify
