// Particle classes, computed from the particles, never hand-listed.
#pragma once

#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mfv::verify {

/// Disjoint classes, decided in this order of precedence:
///   interface           the support contains a particle of another side, or the interface
///                       blocked some of its neighbours (visibility: a crack)
///   near-wall           the support contains a wall particle (ParticleSet::wall)
///   corner              the support is cut by the domain box in two or more axes
///   boundary            ... in exactly one axis (a free boundary)
///   interior-uniform    neither, and the stencil is point-symmetric with equal volumes
///   interior-perturbed  neither, otherwise
/// "Cut" means the support ball reaches beyond the domain box: x_a - radius < lo_a or
/// x_a + radius > hi_a. The domain box is the particles' bounding box.
/// Wall particles have the class `wall`, which is never judged (not among all_particle_classes()).
enum class ParticleClass { interior_uniform, interior_perturbed, boundary, corner, interface, near_wall, wall };
inline constexpr int n_particle_classes = 7;

const char* to_string(ParticleClass c);
std::optional<ParticleClass> particle_class_from_string(std::string_view s);
std::vector<ParticleClass> all_particle_classes();
/// The classes a table shows: all_particle_classes(), near-wall only when `with_walls` (a run
/// with no wall particle keeps the columns it had before walls existed).
std::vector<ParticleClass> table_classes(bool with_walls);

/// blocked (optional): per particle, the neighbours visibility removed. Along a periodic axis the
/// support is never cut (the particles include their periodic images).
/// extent (optional): the box whose faces cut supports, in place of the particles' bounding box
/// (a part of a decomposed set classifies as the whole).
template <int Dim, typename Scalar>
struct Extent {
  Vec<Dim, Scalar> lo, hi;
};

template <int Dim, typename Scalar>
std::vector<ParticleClass> classify_particles(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                                              Scalar radius, const std::vector<int>* blocked = nullptr,
                                              const std::array<bool, 3>& periodic = {false, false, false},
                                              const Extent<Dim, Scalar>* extent = nullptr);

/// The same with each particle's own reach (per-particle h: the largest pair radius its stencil
/// can have, support_reach()) in place of one radius.
template <int Dim, typename Scalar>
std::vector<ParticleClass> classify_particles(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                                              std::span<const Scalar> reach, const std::vector<int>* blocked = nullptr,
                                              const std::array<bool, 3>& periodic = {false, false, false},
                                              const Extent<Dim, Scalar>* extent = nullptr);

/// Per particle i, the largest pair radius of its stencil under the mode (mfv/core/smoothing.hpp):
/// r_i in gather mode, else the largest of r_i and the r_j of its neighbours. radii[j] = kappa h_j.
template <typename Scalar>
std::vector<Scalar> support_reach(std::span<const Scalar> radii, const NeighborLists& neighbors, HMode mode);

}  // namespace mfv::verify
