// Particle sets, classes and polynomial fields for the scheme tests.
#pragma once

#include "mfv/fields/polynomial.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/moment_engine.hpp"

#include <ostream>

#include <string>
#include <vector>

namespace mfv {
inline std::ostream& operator<<(std::ostream& os, SolveStatus s) { return os << to_string(s); }
}  // namespace mfv

namespace mfv::test {

/// Where a particle sits, from its neighbourhood (computed, not hand-listed).
enum class Where { interior, boundary, interface, interface_boundary };

inline const char* to_string(Where w) {
  switch (w) {
    case Where::interior: return "interior";
    case Where::boundary: return "boundary";
    case Where::interface: return "interface";
    case Where::interface_boundary: return "interface+boundary";
  }
  return "?";
}

/// A perturbed lattice with n particles per axis, spacing dx, each coordinate moved uniformly
/// by up to `perturbation` dx, and a planar interface: side 1 for x >= split (before the move).
template <int Dim, typename S>
ParticleSet<Dim, S> perturbed_case(int n, S dx, S perturbation, std::uint64_t seed, S split) {
  std::array<int, Dim> counts;
  counts.fill(n);
  auto set = lattice<Dim, S>(counts, dx, Vec<Dim, S>::Constant(-S(n - 1) * dx / 2));
  for (std::size_t j = 0; j < set.size(); ++j) set.sides[j] = set.positions[j][0] >= split ? 1 : 0;
  if (perturbation > S(0)) perturb(set, perturbation * dx, seed);
  return set;
}

/// Class of particle i: boundary if its support reaches beyond the lattice's bounding box,
/// interface if it has neighbours on another side.
template <int Dim, typename S>
Where classify_particle(const ParticleSet<Dim, S>& set, const NeighborLists& nb, std::size_t i, S radius) {
  Vec<Dim, S> lo = set.positions[0], hi = set.positions[0];
  for (const auto& p : set.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool boundary = false;
  for (int a = 0; a < Dim; ++a)
    boundary = boundary || set.positions[i][a] - radius < lo[a] || set.positions[i][a] + radius > hi[a];
  bool interface = false;
  for (const Index j : nb.of(i)) interface = interface || set.sides[j] != set.sides[i];
  if (interface) return boundary ? Where::interface_boundary : Where::interface;
  return boundary ? Where::boundary : Where::interior;
}

/// A polynomial of total degree exactly `deg` with seeded coefficients in [-1, 1] (the top-degree
/// monomials get |c| >= 0.5 so the degree is real), in (x - centre).
template <int Dim, typename S>
Polynomial<Dim, S> random_polynomial(int deg, SplitMix64& rng, const Vec<Dim, S>& centre) {
  // Expand prod (x_a - c_a)^e_a into monomials of x.
  std::vector<typename Polynomial<Dim, S>::Term> terms;
  for (const auto& e : taylor_basis<Dim>(deg)) {
    S c = S(2) * rng.uniform<S>() - S(1);
    if (degree<Dim>(e) == deg) c = c < 0 ? c - S(0.5) : c + S(0.5);
    // Binomial expansion of each factor.
    std::vector<typename Polynomial<Dim, S>::Term> prod{{MultiIndex<Dim>{}, c}};
    for (int a = 0; a < Dim; ++a) {
      std::vector<typename Polynomial<Dim, S>::Term> next;
      for (const auto& t : prod) {
        S binom = 1;
        for (int k = 0; k <= e[a]; ++k) {
          auto u = t;
          u.exponent[a] += k;
          u.coefficient *= binom * std::pow(-centre[a], e[a] - k);
          next.push_back(u);
          binom = binom * S(e[a] - k) / S(k + 1);
        }
      }
      prod = next;
    }
    terms.insert(terms.end(), prod.begin(), prod.end());
  }
  return Polynomial<Dim, S>(terms);
}

}  // namespace mfv::test
