#include "mfv/verify/cases/classes.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace mfv::verify {

const char* to_string(ParticleClass c) {
  switch (c) {
    case ParticleClass::interior_uniform: return "interior-uniform";
    case ParticleClass::interior_perturbed: return "interior-perturbed";
    case ParticleClass::boundary: return "boundary";
    case ParticleClass::corner: return "corner";
    case ParticleClass::interface: return "interface";
    case ParticleClass::near_wall: return "near-wall";
    case ParticleClass::wall: return "wall";
  }
  return "?";
}

std::vector<ParticleClass> all_particle_classes() {
  return {ParticleClass::interior_uniform, ParticleClass::interior_perturbed, ParticleClass::boundary,
          ParticleClass::corner, ParticleClass::interface, ParticleClass::near_wall};
}

std::vector<ParticleClass> table_classes(bool with_walls) {
  auto out = all_particle_classes();
  if (!with_walls) std::erase(out, ParticleClass::near_wall);
  return out;
}

std::optional<ParticleClass> particle_class_from_string(std::string_view s) {
  for (const auto c : all_particle_classes())
    if (s == to_string(c)) return c;
  return std::nullopt;
}

namespace {

/// Point symmetry of the stencil: for every neighbour offset r there is one at -r (to 1e-9 h)
/// with the same volume (to 1e-12 relative).
template <int Dim, typename Scalar>
bool symmetric_stencil(const ParticleSet<Dim, Scalar>& p, std::span<const Index> nb, std::size_t i, Scalar radius) {
  using Key = std::array<long long, 3>;
  const Scalar quantum = radius * Scalar(1e-9);
  std::vector<std::pair<Key, Index>> keys;
  keys.reserve(nb.size());
  for (const Index j : nb) {
    Key k{0, 0, 0};
    for (int a = 0; a < Dim; ++a)
      k[static_cast<std::size_t>(a)] = std::llround(static_cast<Real>((p.positions[j][a] - p.positions[i][a]) / quantum));
    keys.emplace_back(k, j);
  }
  std::sort(keys.begin(), keys.end());
  for (const auto& [k, j] : keys) {
    const Key neg{-k[0], -k[1], -k[2]};
    const auto it = std::lower_bound(keys.begin(), keys.end(), std::pair<Key, Index>(neg, 0));
    if (it == keys.end() || it->first != neg) return false;
    if (std::fabs(p.volumes[it->second] - p.volumes[j]) > Scalar(1e-12) * p.volumes[j]) return false;
  }
  return true;
}

}  // namespace

template <int Dim, typename Scalar>
std::vector<ParticleClass> classify_particles(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                                              Scalar radius, const std::vector<int>* blocked,
                                              const std::array<bool, 3>& periodic, const Extent<Dim, Scalar>* extent) {
  const std::vector<Scalar> reach(particles.size(), radius);
  return classify_particles<Dim, Scalar>(particles, neighbors, std::span<const Scalar>(reach), blocked, periodic, extent);
}

template <typename Scalar>
std::vector<Scalar> support_reach(std::span<const Scalar> radii, const NeighborLists& neighbors, HMode mode) {
  std::vector<Scalar> out(radii.begin(), radii.end());
  if (mode == HMode::gather) return out;
  for (std::size_t i = 0; i < out.size() && i < neighbors.size(); ++i)
    for (const Index j : neighbors.of(i)) out[i] = std::max(out[i], radii[j]);
  return out;
}

template <int Dim, typename Scalar>
std::vector<ParticleClass> classify_particles(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                                              std::span<const Scalar> reach, const std::vector<int>* blocked,
                                              const std::array<bool, 3>& periodic, const Extent<Dim, Scalar>* extent) {
  std::vector<ParticleClass> out(particles.size(), ParticleClass::interior_perturbed);
  if (particles.size() == 0) return out;
  Vec<Dim, Scalar> lo = particles.positions[0], hi = lo;
  for (const auto& x : particles.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (extent) lo = extent->lo, hi = extent->hi;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const auto nb = neighbors.of(i);
    const Scalar radius = reach[i];
    if (particles.is_wall(i)) {
      out[i] = ParticleClass::wall;
      continue;
    }
    bool interface = false, near_wall = false;
    for (const Index j : nb) {
      interface = interface || particles.sides[j] != particles.sides[i];
      near_wall = near_wall || particles.is_wall(j);
    }
    if (blocked && (*blocked)[i] > 0) interface = true;
    int cut_axes = 0;
    for (int a = 0; a < Dim; ++a) {
      if (periodic[static_cast<std::size_t>(a)]) continue;
      const Scalar x = particles.positions[i][a];
      cut_axes += (x - radius < lo[a] || x + radius > hi[a]) ? 1 : 0;
    }
    if (interface) out[i] = ParticleClass::interface;
    else if (near_wall) out[i] = ParticleClass::near_wall;
    else if (cut_axes >= 2) out[i] = ParticleClass::corner;
    else if (cut_axes == 1) out[i] = ParticleClass::boundary;
    else if (symmetric_stencil(particles, nb, i, radius)) out[i] = ParticleClass::interior_uniform;
  }
  return out;
}

template std::vector<ParticleClass> classify_particles<1, Real>(const ParticleSet<1, Real>&, const NeighborLists&, Real, const std::vector<int>*,
                                                                         const std::array<bool, 3>&, const Extent<1, Real>*);
template std::vector<ParticleClass> classify_particles<2, Real>(const ParticleSet<2, Real>&, const NeighborLists&, Real, const std::vector<int>*,
                                                                         const std::array<bool, 3>&, const Extent<2, Real>*);
template std::vector<ParticleClass> classify_particles<3, Real>(const ParticleSet<3, Real>&, const NeighborLists&, Real, const std::vector<int>*,
                                                                         const std::array<bool, 3>&, const Extent<3, Real>*);
template std::vector<ParticleClass> classify_particles<1, double>(const ParticleSet<1, double>&, const NeighborLists&, double, const std::vector<int>*,
                                                                         const std::array<bool, 3>&, const Extent<1, double>*);
template std::vector<ParticleClass> classify_particles<2, double>(const ParticleSet<2, double>&, const NeighborLists&, double, const std::vector<int>*,
                                                                         const std::array<bool, 3>&, const Extent<2, double>*);
template std::vector<ParticleClass> classify_particles<3, double>(const ParticleSet<3, double>&, const NeighborLists&, double, const std::vector<int>*,
                                                                         const std::array<bool, 3>&, const Extent<3, double>*);

template std::vector<ParticleClass> classify_particles<1, Real>(const ParticleSet<1, Real>&, const NeighborLists&, std::span<const Real>,
                                                                         const std::vector<int>*, const std::array<bool, 3>&, const Extent<1, Real>*);
template std::vector<ParticleClass> classify_particles<1, double>(const ParticleSet<1, double>&, const NeighborLists&, std::span<const double>,
                                                                         const std::vector<int>*, const std::array<bool, 3>&, const Extent<1, double>*);
template std::vector<ParticleClass> classify_particles<2, Real>(const ParticleSet<2, Real>&, const NeighborLists&, std::span<const Real>,
                                                                         const std::vector<int>*, const std::array<bool, 3>&, const Extent<2, Real>*);
template std::vector<ParticleClass> classify_particles<2, double>(const ParticleSet<2, double>&, const NeighborLists&, std::span<const double>,
                                                                         const std::vector<int>*, const std::array<bool, 3>&, const Extent<2, double>*);
template std::vector<ParticleClass> classify_particles<3, Real>(const ParticleSet<3, Real>&, const NeighborLists&, std::span<const Real>,
                                                                         const std::vector<int>*, const std::array<bool, 3>&, const Extent<3, Real>*);
template std::vector<ParticleClass> classify_particles<3, double>(const ParticleSet<3, double>&, const NeighborLists&, std::span<const double>,
                                                                         const std::vector<int>*, const std::array<bool, 3>&, const Extent<3, double>*);
template std::vector<Real> support_reach<Real>(std::span<const Real>, const NeighborLists&, HMode);
template std::vector<double> support_reach<double>(std::span<const double>, const NeighborLists&, HMode);

}  // namespace mfv::verify
