// How a case becomes what its checks run on: its particle set (generated or read, sides from
// its interface), and per kernel the set-up every check of the case shares (h, neighbours,
// classes), computed once per (case, kernel).
#pragma once

#include "mfv/core/smoothing.hpp"
#include "mfv/core/types.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/geometry/interface.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/verify/cases/case_spec.hpp"
#include "mfv/verify/cases/classes.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// The particles of a case: a lattice (graded, perturbed with the case's seed, with particles
/// added on the interface when asked), a particle file, or one of the seed paper's layouts;
/// sides from the interface at the final positions (regions closed: on the boundary is 1).
/// InputError for a generator of another dimension or an unreadable file.
template <int Dim>
ParticleSet<Dim, Real> case_particles(const CaseSpec& c, const geometry::Interface<Dim>* interface);

/// The case's dimension: given, or read from its particle file's header.
int case_dimension(const CaseSpec& c);

/// The case's periodic box (CaseSpec::periodic): [0, count dx) along a lattice's periodic axes,
/// the given bounds for a file. InputError for a periodic axis beyond Dim.
template <int Dim>
PeriodicBox<Dim> case_periodic_box(const CaseSpec& c);

/// Everything computed once per (case, kernel): particles, h, neighbours, classes, the centre of
/// the bounding box (the origin of the test monomials), the sides present and, with visibility,
/// the neighbours the interface blocked per particle. On a periodic case the particles are the
/// case's (rows 0..n_originals-1, the only ones judged; `classes` has one entry per original)
/// followed by their periodic images, `origin` maps every row to the original it copies, and
/// the test fields are sampled at every row's own position (a monomial seen across the seam).
template <int Dim>
struct Setup {
  const CaseSpec& spec;
  Kernel kernel;
  ParticleSet<Dim, Real> particles;
  Real h;
  NeighborLists neighbors;
  std::vector<ParticleClass> classes;
  Vec<Dim, Real> centre;
  std::vector<int> sides_present;
  std::vector<int> blocked;  ///< neighbours removed by visibility, per particle
  std::size_t n_originals = 0;  ///< the case's particles; the rest are periodic images
  std::vector<Index> origin;    ///< periodic: the original of every row; empty otherwise
  /// The neighbour lists of the positions rounded to double, searched in double (and filtered by
  /// visibility as `neighbors` is): a memo of the precision check, the same for every scheme.
  mutable std::optional<NeighborLists> double_neighbors;
  /// How the checks smooth: Smoothing(h), or the particles' own h (a case with h_per_particle;
  /// h is then a nominal scale: the lattice's h_over_dx dx, a file's median h).
  Smoothing<Real> smoothing = Smoothing<Real>(Real(0));
};

/// The smoothing length of particle i: its own (per-particle h) or the case's.
template <int Dim>
Real h_of(const Setup<Dim>& s, std::size_t i) {
  return s.smoothing.per_particle ? s.particles.h[i] : s.h;
}

template <int Dim>
Setup<Dim> make_setup(const CaseSpec& spec, const ParticleSet<Dim, Real>& particles, const std::string& kernel_name,
                      const geometry::Interface<Dim>* interface);

/// A case's per-particle smoothing lengths (CaseSpec::h_per_particle) for a nominal h: a generated
/// case's h_j = (h / dx) V_j^(1/d), h following the local spacing; a particle file keeps its own
/// column. InputError when the particles end up without one.
template <int Dim>
void give_case_smoothing_lengths(const CaseSpec& spec, ParticleSet<Dim, Real>& particles, Real h);

/// Up to n of the members, evenly spaced (deterministic).
std::vector<Index> sample_particles_of(const std::vector<Index>& members, std::size_t n);

/// Up to n particles of each class the case judges, evenly spaced in index order, ascending.
template <int Dim>
std::vector<Index> sample_particles(const Setup<Dim>& s, int n);

/// The field a FieldSpec names: a seed function, one polynomial, or one polynomial per side.
template <int Dim>
PiecewisePolynomial<Dim, Real> reference_field(const FieldSpec& f);

}  // namespace mfv::verify
