// Particle set generators. Deterministic: the same arguments give the same bits everywhere.
#pragma once

#include "mfv/particles/particle_set.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mfv {

/// SplitMix64 (Steele, Lea & Flood 2014): a fully specified 64-bit generator, so that seeded
/// sets are identical on every platform (std:: distributions are not).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform in [0, 1), using the top mantissa-many bits of next().
  template <typename Scalar>
  Scalar uniform();
  /// Advances the state as n calls of next() would (the generator is a counter).
  void discard(std::uint64_t n) { state_ += n * 0x9E3779B97F4A7C15ull; }

 private:
  std::uint64_t state_;
};

/// counts[0] x counts[1] x ... particles at origin + (i, j, k) dx, volume dx^Dim, side 0.
/// x varies fastest. Throws InputError for non-positive counts or spacing.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> lattice(const std::array<int, Dim>& counts, Scalar dx,
                                 const Vec<Dim, Scalar>& origin);

/// A part of a lattice: the planes first <= index < end along `axis`. The particles of a part
/// are those of the whole lattice in the whole's order, bit for bit; `global` holds the index of
/// each in the whole (lattice order, x fastest).
struct LatticePart {
  int axis = 0;
  int first = 0, end = 0;
  std::vector<std::size_t>* global = nullptr;  ///< filled if given
};

/// A graded lattice: along every axis the spacings are dx, dx r, dx r^2, ... (r = ratio >= 1),
/// starting at origin; the volume of a particle is the product of the spacings to its next
/// neighbour along each axis (the last particle of a row repeats the previous spacing).
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> graded_lattice(const std::array<int, Dim>& counts, Scalar dx, Scalar ratio,
                                        const Vec<Dim, Scalar>& origin);
/// One axis of graded_lattice: the n coordinates (from origin, spacings dx, dx r, dx r^2, ...;
/// for r = 1 origin + k dx, as lattice places them) and the spacing of each to its next (the last
/// repeats the one before). Throws InputError unless r >= 1.
template <typename Scalar>
struct LatticeAxis {
  std::vector<Scalar> coordinate, width;
};
template <typename Scalar>
LatticeAxis<Scalar> lattice_axis(int n, Scalar dx, Scalar ratio, Scalar origin);

/// The part of graded_lattice(counts, dx, ratio, origin) (ratio 1: of lattice) in `part`.
/// Throws InputError for an empty or out-of-range part.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> lattice_part(const std::array<int, Dim>& counts, Scalar dx, Scalar ratio, const Vec<Dim, Scalar>& origin,
                                      const LatticePart& part);

/// A sharply graded lattice: the box of lattice(counts, dx, origin) with its lower half along x
/// at spacing dx and its upper half at spacing step dx (step >= 2 an integer; counts[0] a
/// multiple of 2 step, the other counts of step). The first coarse column lies (dx + step dx) / 2
/// after the last fine one; the coarse rows are centred in the fine rows' extent. Volumes are
/// the spacing to the power Dim. Throws InputError for counts that do not divide.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> stepped_lattice(const std::array<int, Dim>& counts, Scalar dx, int step,
                                         const Vec<Dim, Scalar>& origin);

/// Appends `layers` (1 to 3) rows of wall particles (kind wall, volume dx^Dim) beyond every face
/// of the box of lattice(counts, dx, origin) whose axis is walled (corners and edges included),
/// on the lattice's continuation; the set's own particles keep their indices and become fluid.
/// Throws InputError for a layer count outside 1..3 or no walled axis.
template <int Dim, typename Scalar>
void add_box_walls(ParticleSet<Dim, Scalar>& set, const std::array<int, Dim>& counts, Scalar dx, const Vec<Dim, Scalar>& origin,
                   int layers, const std::array<bool, 3>& walled = {true, true, true});

/// A disk (2D) or ball (3D) on the lattice of spacing dx through `centre`: the points with
/// |x - centre| < radius are fluid, those with radius <= |x - centre| < radius + layers dx wall
/// particles (layers 1 to 3), in lattice order (x fastest); volume dx^Dim. 1D is the segment.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> ball_with_walls(Scalar radius, Scalar dx, int layers, const Vec<Dim, Scalar>& centre);

/// Moves every coordinate of every particle by amplitude * (2u - 1), u uniform in [0, 1) from
/// SplitMix64(seed), particle by particle, x before y before z; wall particles stay (and draw no
/// numbers). Volumes are kept. Records the
/// seed in the provenance. Throws InputError unless 0 <= amplitude.
template <int Dim, typename Scalar>
void perturb(ParticleSet<Dim, Scalar>& particles, Scalar amplitude, std::uint64_t seed);

/// perturb() of a part of a set without wall particles: particle k moves as particle global[k]
/// of the whole would (its numbers drawn at position Dim global[k] of the stream).
template <int Dim, typename Scalar>
void perturb_part(ParticleSet<Dim, Scalar>& particles, Scalar amplitude, std::uint64_t seed, std::span<const std::size_t> global);

/// Gives every particle its own smoothing length from its volume, h_j = eta V_j^(1/Dim) (h
/// proportional to the local spacing, as adaptive SPH codes set it), and records eta in the
/// provenance. Throws InputError unless eta > 0.
template <int Dim, typename Scalar>
void smoothing_from_volumes(ParticleSet<Dim, Scalar>& particles, Scalar eta);

/// Renumbers the particles: particle k becomes the old particle perm[k]. Positions, volumes,
/// sides, h and every field column move together; `why` is recorded in the provenance. Throws
/// InputError unless perm is a permutation of 0, ..., size() - 1.
template <int Dim, typename Scalar>
void renumber(ParticleSet<Dim, Scalar>& particles, std::span<const std::size_t> perm, const std::string& why);

/// Renumbers the particles at random: particle k becomes the old particle perm[k], perm a
/// Fisher-Yates permutation (k from the last down to 1, swapped with j = next() mod (k + 1)) of
/// SplitMix64(seed). Positions, volumes, sides and every field column move together. Records the
/// seed in the provenance and returns perm. For measuring what a numbering unlike the particles'
/// positions costs, and for checking that results do not depend on it.
template <int Dim, typename Scalar>
std::vector<std::size_t> shuffle(ParticleSet<Dim, Scalar>& particles, std::uint64_t seed);

/// The layouts of Yan & Xu (2015). Particle numbers in the paper are 1-based positions in the
/// row: particle p sits at x = p (before any move) and is row p - 1 here (Figs. 2, 4, 6), and
/// row p - 7 of Fig. 5. Spacing 1, V = 1.
namespace seed {

/// Fig. 2: x = 1..20, interface at x = 10.5 (eq. 13): particles 11..20 have side 1. Particle 11
/// moves by m in [-0.5, 0.5), particle 12 by n in [-0.5, 1).
template <typename Scalar>
ParticleSet<1, Scalar> fig2(Scalar m, Scalar n);

/// Fig. 4: x = 1..20, side 1 for x > 10 (eqs. 29-31).
template <typename Scalar>
ParticleSet<1, Scalar> fig4();

/// Fig. 5: x = 7..14, one side, free boundaries at particles 7 and 14.
template <typename Scalar>
ParticleSet<1, Scalar> fig5();

/// Fig. 6 as read in docs/seed.md: Fig. 4 with particle 8 moved by m in (-0.5, 0.5) and
/// particle 10 by n in (0, 0.5); the sides are the material labels of Fig. 4 (particle 10
/// stays on side 0 wherever it moves).
template <typename Scalar>
ParticleSet<1, Scalar> fig6(Scalar m, Scalar n);

/// Fig. 8: y = -5, -4.75, ..., 5 (spacing 0.25); x = 0, +-0.25, +-0.75, +-1, +-1.5, ... (spacings
/// alternating 0.25, 0.5 outwards from 0) up to |x| <= 5; V = 0.375 * 0.25 (mean x spacing times
/// y spacing); side 1 for x >= 0 (eq. 33 puts x = 0 on the x >= 0 side), side 0 for x < 0.
template <typename Scalar>
ParticleSet<2, Scalar> fig8();

}  // namespace seed

}  // namespace mfv
