#include "mfv/verify/cases/interfaces.hpp"

#include "mfv/core/error.hpp"

#include <cmath>

namespace mfv::verify {

template <int Dim>
std::unique_ptr<geometry::Interface<Dim>> make_interface(const InterfaceSpec& spec) {
  const int d = spec.dimension();
  if (d != 0 && d != Dim)
    throw InputError(spec.source + ": a " + std::to_string(d) + "D " + spec.type + " interface used with " + std::to_string(Dim) +
                     "D particles");
  std::unique_ptr<geometry::Interface<Dim>> out;
  const auto vec = [&](const std::vector<Real>& v) {
    Vec<Dim, Real> x;
    for (int a = 0; a < Dim; ++a) x[a] = v[static_cast<std::size_t>(a)];
    return x;
  };
  if (spec.type == "halfspace" || spec.type == "sphere") {
    try {
      out = spec.type == "halfspace" ? geometry::make_halfspace<Dim>(vec(spec.normal), spec.offset)
                                     : geometry::make_sphere<Dim>(vec(spec.center), spec.radius);
    } catch (const InputError& e) {
      throw InputError(spec.source + ": " + e.what());
    }
  } else if constexpr (Dim == 2) {
    // The geometry module names the source in its own messages.
    std::vector<Vec<2, Real>> pts;
    if (spec.type == "polygon" && !spec.file.empty()) pts = geometry::read_vertices_csv(spec.file);
    for (const auto& p : spec.points) pts.emplace_back(p[0], p[1]);
    if (spec.type == "polygon") out = geometry::make_polygon(pts, spec.file.empty() ? spec.source : spec.file);
    else if (spec.type == "crack") out = geometry::make_crack(pts, spec.source);
  } else if constexpr (Dim == 3) {
    if (spec.type == "mesh") out = geometry::load_mesh(spec.file);
  }
  if (!out) throw InputError(spec.source + ": unknown interface type '" + spec.type + "'");
  if (spec.visibility) out->visibility = *spec.visibility;
  return out;
}

/// Lattice particles closer than 0.3 dx to an added interface particle are dropped, so that no
/// two particles nearly coincide.
template <int Dim>
void add_interface_particles(ParticleSet<Dim, Real>& set, const geometry::Interface<Dim>& interface, Real dx) {
  Vec<Dim, Real> lo = set.positions[0], hi = lo;
  for (const auto& x : set.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  std::vector<Vec<Dim, Real>> added;
  for (const auto& p : interface.points_on(dx, lo, hi)) {
    bool inside_box = true;
    for (int a = 0; a < Dim; ++a) inside_box = inside_box && p[a] >= lo[a] && p[a] <= hi[a];
    bool duplicate = false;
    for (const auto& q : added) duplicate = duplicate || (q - p).squaredNorm() < Real(0.01) * dx * dx;
    if (inside_box && !duplicate) added.push_back(p);
  }
  ParticleSet<Dim, Real> kept;
  kept.provenance = set.provenance;
  kept.field_names = set.field_names;
  kept.fields.assign(set.fields.size(), {});
  for (std::size_t j = 0; j < set.size(); ++j) {
    bool close = false;
    for (const auto& q : added) close = close || (set.positions[j] - q).squaredNorm() < Real(0.09) * dx * dx;
    if (!close) kept.add(set.positions[j], set.volumes[j], set.sides[j]);
  }
  for (const auto& q : added) kept.add(q, std::pow(dx, Dim), 0);
  kept.provenance.push_back(std::to_string(added.size()) + " particles placed on the interface (" + interface.describe() +
                            "), lattice particles within 0.3 dx of them removed");
  set = std::move(kept);
}

template std::unique_ptr<geometry::Interface<1>> make_interface<1>(const InterfaceSpec&);
template std::unique_ptr<geometry::Interface<2>> make_interface<2>(const InterfaceSpec&);
template std::unique_ptr<geometry::Interface<3>> make_interface<3>(const InterfaceSpec&);
template void add_interface_particles<1>(ParticleSet<1, Real>&, const geometry::Interface<1>&, Real);
template void add_interface_particles<2>(ParticleSet<2, Real>&, const geometry::Interface<2>&, Real);
template void add_interface_particles<3>(ParticleSet<3, Real>&, const geometry::Interface<3>&, Real);

}  // namespace mfv::verify
