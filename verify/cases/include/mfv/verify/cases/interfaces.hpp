// Interfaces of suites and of `mfverify eval --interface`: from their TOML description to the
// geometry module's shapes.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/geometry/interface.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/verify/cases/case_spec.hpp"

#include <memory>

namespace mfv::verify {

/// The shape an interface description names, in Dim dimensions. Throws InputError (naming the
/// description's source) for a shape of another dimension or an invalid shape.
template <int Dim>
std::unique_ptr<geometry::Interface<Dim>> make_interface(const InterfaceSpec& spec);

/// Adds particles exactly on the interface (Interface::points_on at spacing dx, within the
/// particles' bounding box), with volume dx^Dim and side 0 (callers classify afterwards); lattice
/// particles closer than 0.3 dx to an added one are dropped, so that no two nearly coincide.
template <int Dim>
void add_interface_particles(ParticleSet<Dim, Real>& set, const geometry::Interface<Dim>& interface, Real dx);

}  // namespace mfv::verify
