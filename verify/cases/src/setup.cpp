#include "mfv/verify/cases/setup.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/particle_files/particle_file.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/cases/interfaces.hpp"

#include <algorithm>
#include <set>

namespace mfv::verify {

template <int Dim>
ParticleSet<Dim, Real> case_particles(const CaseSpec& c, const geometry::Interface<Dim>* interface) {
  ParticleSet<Dim, Real> set;
  if (c.generator == "lattice") {
    std::array<int, Dim> counts{};
    for (int a = 0; a < Dim; ++a) counts[static_cast<std::size_t>(a)] = c.count[static_cast<std::size_t>(a)];
    set = c.step > 1 ? stepped_lattice<Dim, Real>(counts, c.dx, c.step, Vec<Dim, Real>::Zero())
                     : graded_lattice<Dim, Real>(counts, c.dx, c.grading, Vec<Dim, Real>::Zero());
    if (c.walls > 0) {
      std::array<bool, 3> walled{};
      for (std::size_t a = 0; a < 3; ++a) walled[a] = !c.periodic[a];
      add_box_walls<Dim, Real>(set, counts, c.dx, Vec<Dim, Real>::Zero(), c.walls, walled);
    }
    if (c.perturbation > 0) perturb(set, c.perturbation * c.dx, c.seed);
    if (c.is_periodic()) wrap_into_box(set, case_periodic_box<Dim>(c));
    if (interface && c.on_interface) add_interface_particles(set, *interface, c.dx);
  } else if (c.generator == "circle") {
    set = ball_with_walls<Dim, Real>(c.radius, c.dx, c.walls, Vec<Dim, Real>::Zero());
    if (c.perturbation > 0) perturb(set, c.perturbation * c.dx, c.seed);
  } else if (c.generator.empty()) {
    set = read_particles<Dim, Real>(c.file, ParticleFileOptions{c.h5_group});
  } else {
    bool made = false;
    if constexpr (Dim == 1) {
      made = true;
      if (c.generator == "seed-fig2") set = seed::fig2<Real>(c.m, c.n);
      else if (c.generator == "seed-fig4") set = seed::fig4<Real>();
      else if (c.generator == "seed-fig5") set = seed::fig5<Real>();
      else if (c.generator == "seed-fig6") set = seed::fig6<Real>(c.m, c.n);
      else made = false;
    }
    if constexpr (Dim == 2) made = c.generator == "seed-fig8" && (set = seed::fig8<Real>(), true);
    if (!made) throw InputError("case '" + c.name + "': generator " + c.generator + " is not " + std::to_string(Dim) + "D");
  }
  if (c.shuffle) shuffle(set, *c.shuffle);
  if (interface) set.sides = geometry::classify_sides<Dim, Real>(set.positions, *interface);
  return set;
}

int case_dimension(const CaseSpec& c) {
  if (c.dimension > 0) return c.dimension;
  return particle_file_dimension(c.file, ParticleFileOptions{c.h5_group});
}

template <int Dim>
PeriodicBox<Dim> case_periodic_box(const CaseSpec& c) {
  PeriodicBox<Dim> box;
  for (std::size_t a = 0; a < 3; ++a) {
    if (!c.periodic[a]) continue;
    if (a >= static_cast<std::size_t>(Dim))
      throw InputError("case '" + c.name + "': periodic axis " + "xyz"[a] + " beyond its " + std::to_string(Dim) + " dimension(s)");
    box.periodic[a] = true;
    box.lo[a] = c.generator == "lattice" ? 0 : c.periodic_lo[a];
    box.hi[a] = c.generator == "lattice" ? c.count[a] * c.dx : c.periodic_hi[a];
  }
  return box;
}

template <int Dim>
Setup<Dim> make_setup(const CaseSpec& spec, const ParticleSet<Dim, Real>& particles, const std::string& kernel_name,
                      const geometry::Interface<Dim>* interface) {
  Setup<Dim> s{spec, Kernel::from_name(kernel_name), particles, 0, {}, {}, Vec<Dim, Real>::Zero(), {}, {}, particles.size(), {}, std::nullopt, Smoothing<Real>(Real(0))};
  if (!particles.wall.empty() && particles.fluid_indices().empty())
    throw InputError("case '" + spec.name + "': every particle is a wall particle (kind wall): there is nothing to judge");
  s.h = spec.h_for(s.kernel.support());
  s.smoothing = Smoothing<Real>(s.h);
  Real radius = Real(s.kernel.support()) * s.h;
  if (spec.h_per_particle) {
    // A file brings its own h (the nominal h: the median).
    give_case_smoothing_lengths(spec, s.particles, s.h);
    std::vector<Real> sorted = s.particles.h;
    std::sort(sorted.begin(), sorted.end());
    if (spec.generator.empty()) s.h = sorted[sorted.size() / 2];
    s.smoothing = Smoothing<Real>::variable(spec.h_mode, s.h);
    radius = Real(s.kernel.support()) * sorted.back();
  }
  if (spec.is_periodic()) {
    if (interface) throw InputError("case '" + spec.name + "': periodic with an interface (an interface is not periodic)");
    s.particles = with_periodic_images(s.particles, case_periodic_box<Dim>(spec), radius, "case '" + spec.name + "'" + (spec.file.empty() ? std::string() : " (" + spec.file + ")"), &s.origin);
  }
  s.neighbors = find_neighbors_for<Dim, Real>(s.particles, s.kernel, s.smoothing);
  if (interface && interface->visibility)
    s.neighbors = geometry::filter_by_visibility<Dim, Real>(s.neighbors, s.particles.positions, *interface, &s.blocked);
  const auto* blocked = s.blocked.empty() ? nullptr : &s.blocked;
  if (spec.h_per_particle) {
    const auto reach = support_reach<Real>(support_radii(s.particles, s.kernel), s.neighbors, spec.h_mode);
    s.classes = classify_particles<Dim, Real>(s.particles, s.neighbors, std::span<const Real>(reach), blocked, spec.periodic);
  } else {
    s.classes = classify_particles(s.particles, s.neighbors, radius, blocked, spec.periodic);
  }
  s.classes.resize(s.n_originals);
  Vec<Dim, Real> lo = particles.positions[0], hi = lo;
  for (const auto& x : particles.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  s.centre = (lo + hi) / Real(2);
  std::set<int> sides(s.particles.sides.begin(), s.particles.sides.end());
  s.sides_present.assign(sides.begin(), sides.end());
  return s;
}

template <int Dim>
void give_case_smoothing_lengths(const CaseSpec& spec, ParticleSet<Dim, Real>& particles, Real h) {
  if (!spec.generator.empty()) smoothing_from_volumes(particles, h / spec.dx);
  if (particles.h.empty())
    throw InputError("case '" + spec.name + "': h_per_particle: " + spec.file + " has no 'h' column (the smoothing length of each particle)");
}

std::vector<Index> sample_particles_of(const std::vector<Index>& members, std::size_t n) {
  std::vector<Index> out;
  const std::size_t take = std::min(members.size(), n);
  for (std::size_t k = 0; k < take; ++k) out.push_back(members[(2 * k + 1) * members.size() / (2 * take)]);
  return out;
}

template <int Dim>
std::vector<Index> sample_particles(const Setup<Dim>& s, int n) {
  std::vector<Index> out;
  for (const auto cls : s.spec.classes) {
    std::vector<Index> members;
    for (std::size_t i = 0; i < s.classes.size(); ++i)
      if (s.classes[i] == cls) members.push_back(static_cast<Index>(i));
    const auto picked = sample_particles_of(members, static_cast<std::size_t>(n));
    out.insert(out.end(), picked.begin(), picked.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

template <int Dim>
PiecewisePolynomial<Dim, Real> reference_field(const FieldSpec& f) {
  if (!f.seed_function.empty()) return seed_function<Dim, Real>(f.seed_function);
  if (!f.everywhere.empty()) return PiecewisePolynomial<Dim, Real>(Polynomial<Dim, Real>::parse(f.everywhere));
  PiecewisePolynomial<Dim, Real> p;
  for (const auto& [side, text] : f.by_side) p.on_side(side, Polynomial<Dim, Real>::parse(text));
  return p;
}

template ParticleSet<1, Real> case_particles<1>(const CaseSpec&, const geometry::Interface<1>*);
template ParticleSet<2, Real> case_particles<2>(const CaseSpec&, const geometry::Interface<2>*);
template ParticleSet<3, Real> case_particles<3>(const CaseSpec&, const geometry::Interface<3>*);
template Setup<1> make_setup<1>(const CaseSpec&, const ParticleSet<1, Real>&, const std::string&, const geometry::Interface<1>*);
template Setup<2> make_setup<2>(const CaseSpec&, const ParticleSet<2, Real>&, const std::string&, const geometry::Interface<2>*);
template Setup<3> make_setup<3>(const CaseSpec&, const ParticleSet<3, Real>&, const std::string&, const geometry::Interface<3>*);
template void give_case_smoothing_lengths<1>(const CaseSpec&, ParticleSet<1, Real>&, Real);
template void give_case_smoothing_lengths<2>(const CaseSpec&, ParticleSet<2, Real>&, Real);
template void give_case_smoothing_lengths<3>(const CaseSpec&, ParticleSet<3, Real>&, Real);
template std::vector<Index> sample_particles<1>(const Setup<1>&, int);
template std::vector<Index> sample_particles<2>(const Setup<2>&, int);
template std::vector<Index> sample_particles<3>(const Setup<3>&, int);
template PeriodicBox<1> case_periodic_box<1>(const CaseSpec&);
template PeriodicBox<2> case_periodic_box<2>(const CaseSpec&);
template PeriodicBox<3> case_periodic_box<3>(const CaseSpec&);
template PiecewisePolynomial<1, Real> reference_field<1>(const FieldSpec&);
template PiecewisePolynomial<2, Real> reference_field<2>(const FieldSpec&);
template PiecewisePolynomial<3, Real> reference_field<3>(const FieldSpec&);

}  // namespace mfv::verify
