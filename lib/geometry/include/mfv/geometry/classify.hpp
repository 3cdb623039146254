// Applying an interface to particles: side labels by region, neighbour lists by visibility.
#pragma once

#include "mfv/geometry/interface.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"

#include <span>
#include <vector>

namespace mfv::geometry {

/// The side of every point (Interface::side).
template <int Dim, typename Scalar>
std::vector<int> classify_sides(std::span<const Vec<Dim, Scalar>> points, const Interface<Dim>& interface);

/// Neighbour lists without the pairs whose segment the interface blocks (the visibility
/// criterion of meshfree fracture methods). Every particle keeps itself. `removed[i]` counts the
/// neighbours particle i lost.
template <int Dim, typename Scalar>
NeighborLists filter_by_visibility(const NeighborLists& neighbors, std::span<const Vec<Dim, Scalar>> points,
                                   const Interface<Dim>& interface, std::vector<int>* removed = nullptr);

/// The parameter intervals of the segment a-b inside the support ball |x - centre| < radius and
/// inside the region: the support domain cut by the region, along a line (2D) or a ray (3D).
template <int Dim>
std::vector<std::pair<Real, Real>> support_region_intervals(const Interface<Dim>& interface, const Vec<Dim, Real>& centre,
                                                            Real radius, const Vec<Dim, Real>& a, const Vec<Dim, Real>& b);

}  // namespace mfv::geometry
