// Periodic boxes by ghost images: a particle within the support radius of a periodic face is
// copied, shifted by the box length, beyond the opposite face (and into the corners where several
// axes are periodic). Neighbour lists over the extended set, evaluated at the originals only,
// give every particle the periodic sums a solver forms; the images carry the originals' volumes,
// sides and field values (periodic fields).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/particles/particle_set.hpp"

#include <array>
#include <string>
#include <vector>

namespace mfv {

/// Which axes are periodic and the box [lo, hi) along each of them.
template <int Dim>
struct PeriodicBox {
  std::array<bool, 3> periodic{false, false, false};
  std::array<long double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
};

/// Which of the axes x, y, z the names select, for a dim-dimensional set. InputError ("'w' is
/// not an axis of the 2D lattice", "axis x given twice"; `what` names the set) for another name,
/// an axis beyond dim or one named twice.
std::array<bool, 3> periodic_axes(const std::vector<std::string>& names, int dim, const std::string& what);

/// "x=0:1,y=0:2" (axis=lo:hi per periodic axis). InputError naming `option` (when not empty) for another text,
/// an axis beyond Dim or repeated, or hi <= lo.
template <int Dim>
PeriodicBox<Dim> parse_periodic(const std::string& text, const std::string& option);

/// The originals (rows 0..n-1, unchanged) followed by their images within `radius` of the box.
/// InputError when a particle lies outside [lo, hi) on a periodic axis (naming its row and the
/// axis; `source` names the input) or when radius >= a box length (one layer of images would
/// not hold every neighbour). `origin`, when given, receives per row of the result the original
/// it copies (the identity on rows 0..n-1).
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> with_periodic_images(const ParticleSet<Dim, Scalar>& particles, const PeriodicBox<Dim>& box, Scalar radius,
                                              const std::string& source, std::vector<Index>* origin = nullptr);

/// Positions wrapped into [lo, hi) along the periodic axes (a periodic lattice after perturbation).
template <int Dim, typename Scalar>
void wrap_into_box(ParticleSet<Dim, Scalar>& particles, const PeriodicBox<Dim>& box);

}  // namespace mfv
