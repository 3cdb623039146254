// Internal to the runner: how cases become particle sets and set-ups. Not installed.
#pragma once

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/canaries.hpp"
#include "mfv/verify/interfaces.hpp"
#include "mfv/verify/registry.hpp"
#include "mfv/verify/suite.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

namespace mfv::verify::detail {

using S = long double;

inline bool glob(const std::string& pattern, const std::string& text) { return fnmatch(pattern.c_str(), text.c_str(), 0) == 0; }

inline bool any_glob(const std::vector<std::string>& patterns, const std::string& text) {
  return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return glob(p, text); });
}


template <int Dim>
ParticleSet<Dim, S> case_particles(const CaseSpec& c, const geometry::Interface<Dim>* interface) {
  ParticleSet<Dim, S> set;
  if (c.generator == "lattice") {
    std::array<int, Dim> counts{};
    for (int a = 0; a < Dim; ++a) counts[static_cast<std::size_t>(a)] = c.count[static_cast<std::size_t>(a)];
    set = graded_lattice<Dim, S>(counts, c.dx, c.grading, Vec<Dim, S>::Zero());
    if (c.perturbation > 0) perturb(set, c.perturbation * c.dx, c.seed);
    if (interface && c.on_interface) add_interface_particles(set, *interface, c.dx);
  } else if (c.generator.empty()) {
    set = read_particle_csv<Dim, S>(c.file);
  } else {
    if constexpr (Dim == 1) {
      if (c.generator == "seed-fig2") return seed::fig2<S>(c.m, c.n);
      if (c.generator == "seed-fig4") return seed::fig4<S>();
      if (c.generator == "seed-fig5") return seed::fig5<S>();
      if (c.generator == "seed-fig6") return seed::fig6<S>(c.m, c.n);
    }
    if constexpr (Dim == 2) {
      if (c.generator == "seed-fig8") return seed::fig8<S>();
    }
    throw InputError("case '" + c.name + "': generator " + c.generator + " is not " + std::to_string(Dim) + "D");
  }
  // Sides from the interface, at the final positions (regions closed: on the boundary is 1).
  if (interface) set.sides = geometry::classify_sides<Dim, S>(set.positions, *interface);
  return set;
}

inline int case_dimension(const CaseSpec& c) {
  if (c.dimension > 0) return c.dimension;
  return particle_csv_dimension(read_file(c.file), c.file);
}

/// The scheme named in the suite: a built-in or a canary.
template <int Dim>
std::unique_ptr<Scheme<Dim, S>> scheme_by_name(const std::string& name) {
  return find_scheme<Dim>(name);
}

/// Everything computed once per (case, kernel): particles, neighbours, classes.
template <int Dim>
struct Setup {
  const CaseSpec& spec;
  Kernel kernel;
  ParticleSet<Dim, S> particles;
  S h;
  NeighborLists neighbors;
  std::vector<ParticleClass> classes;
  Vec<Dim, S> centre;
  std::vector<int> sides_present;
  std::vector<int> blocked;  ///< neighbours removed by visibility, per particle
};

template <int Dim>
Setup<Dim> make_setup(const CaseSpec& spec, const ParticleSet<Dim, S>& particles, const std::string& kernel_name,
                      const geometry::Interface<Dim>* interface) {
  Setup<Dim> s{spec, Kernel::from_name(kernel_name), particles, 0, {}, {}, Vec<Dim, S>::Zero(), {}, {}};
  s.h = spec.h_for(s.kernel.support());
  const S radius = S(s.kernel.support()) * s.h;
  s.neighbors = find_neighbors<Dim, S>(s.particles.positions, radius);
  if (interface && interface->visibility)
    s.neighbors = geometry::filter_by_visibility<Dim, S>(s.neighbors, s.particles.positions, *interface, &s.blocked);
  s.classes = classify_particles(s.particles, s.neighbors, radius, s.blocked.empty() ? nullptr : &s.blocked);
  Vec<Dim, S> lo = s.particles.positions[0], hi = lo;
  for (const auto& x : s.particles.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  s.centre = (lo + hi) / S(2);
  std::set<int> sides(s.particles.sides.begin(), s.particles.sides.end());
  s.sides_present.assign(sides.begin(), sides.end());
  return s;
}

/// Up to n of the members, evenly spaced (deterministic).
inline std::vector<Index> sample_particles_of(const std::vector<Index>& members, std::size_t n) {
  std::vector<Index> out;
  const std::size_t take = std::min(members.size(), n);
  for (std::size_t k = 0; k < take; ++k) out.push_back(members[(2 * k + 1) * members.size() / (2 * take)]);
  return out;
}

/// Up to n particles of each class, evenly spaced in index order (deterministic).
template <int Dim>
std::vector<Index> sample_particles(const Setup<Dim>& s, int n) {
  std::vector<Index> out;
  for (const auto cls : s.spec.classes) {
    std::vector<Index> members;
    for (std::size_t i = 0; i < s.classes.size(); ++i)
      if (s.classes[i] == cls) members.push_back(static_cast<Index>(i));
    const std::size_t take = std::min<std::size_t>(members.size(), static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < take; ++k) out.push_back(members[(2 * k + 1) * members.size() / (2 * take)]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

template <int Dim>
PiecewisePolynomial<Dim, S> reference_field(const FieldSpec& f) {
  if (!f.seed_function.empty()) return seed_function<Dim, S>(f.seed_function);
  if (!f.everywhere.empty()) return PiecewisePolynomial<Dim, S>(Polynomial<Dim, S>::parse(f.everywhere));
  PiecewisePolynomial<Dim, S> p;
  for (const auto& [side, text] : f.by_side) p.on_side(side, Polynomial<Dim, S>::parse(text));
  return p;
}

inline std::string unit_id(const std::string& type, const CaseSpec& c, const std::string& kernel, const std::string& scheme) {
  return type + "/" + c.name + "/" + kernel + "/" + scheme;
}


}  // namespace mfv::verify::detail

namespace mfv::verify {
struct CheckResult;
/// The kernel checks (kernel_checks.cpp): for every kernel matching the globs and d = 1, 2, 3,
/// the normalisation and the per-axis second moment by GSL quadrature of the library's profile
/// against 1 and the 50-digit twin's exact value; the cubic's closed forms of DESIGN.md.
std::vector<CheckResult> kernel_checks(const std::vector<std::string>& kernel_globs);
}  // namespace mfv::verify
