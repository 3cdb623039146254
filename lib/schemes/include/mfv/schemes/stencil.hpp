// The stencil of one particle: its neighbours with the kernel derivatives every scheme needs.
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/smoothing.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"

#include <type_traits>
#include <vector>

namespace mfv {

/// Everything a scheme needs about the neighbourhood N(i) of particle i, in the shifted and
/// scaled frame rho = (x_j - x_i) / h. Entry k describes neighbour j[k] (ascending; i itself is
/// one of them). psi(k, t) is the dimensionless, unnormalised kernel derivative D^t w(rho_k)
/// with respect to rho (that is, with respect to x_j), t the canonical position of the
/// multi-index; the physical derivative is D^t W = normalisation / h^(Dim + |t|) * psi(k, t).
///
/// With per-particle smoothing lengths (Smoothing::per_particle) h is h_i, rho = (x_j - x_i) / h_i,
/// and psi holds the pair kernel's derivatives (mfv/core/smoothing.hpp) expressed in that frame:
/// for a pair kernel W(x, H), D^t W = normalisation / H^(Dim + |t|) w^(t)(x / H) is stored as
/// psi = (h_i / H)^(Dim + |t|) w^(t)(x_ij / H) (average: the mean of the two). So every scheme,
/// reading D^t W = normalisation / h^(Dim + |t|) psi, computes with the pair kernel unchanged.
template <int Dim, typename Scalar>
struct Stencil {
  Index i = 0;
  Scalar h = 0;
  Scalar normalisation = 0;  ///< alpha_d h^d of the kernel
  int max_order = 0;         ///< kernel derivatives are stored for |t| <= max_order
  int n_terms = 1;           ///< n_taylor_terms(Dim, max_order)
  int side_i = 0;
  std::size_t self = 0;  ///< entry k with j[k] == i
  std::vector<Index> j;
  std::vector<Vec<Dim, Scalar>> rho;
  std::vector<Scalar> volume;
  std::vector<char> same_side;  ///< s_j == s_i (the set S(i)); the others form O(i)
  std::vector<int> side;        ///< s_j
  std::vector<Scalar> psi_values;
  HMode mode = HMode::gather;
  bool per_particle = false;  ///< h_j below holds each entry's own h (else h is everyone's)
  std::vector<Scalar> h_j;    ///< per_particle: h of neighbour j[k]; empty otherwise

  std::size_t size() const { return j.size(); }
  Scalar psi(std::size_t k, int t) const {
    return psi_values[k * static_cast<std::size_t>(n_terms) + static_cast<std::size_t>(t)];
  }
  int n_same_side() const;
};

/// Fills `out` for particle i (reusing its storage). neighbors must come from a search with
/// radius kernel.support() * h over the same particles (per-particle h: the radii
/// kernel.support() * h_j and the smoothing's mode, neighbor_lists.hpp); a number converts to a
/// uniform smoothing.
template <int Dim, typename Scalar>
void build_stencil(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                   const Kernel& kernel, const std::type_identity_t<Smoothing<Scalar>>& smoothing, Index i,
                   int max_order, Stencil<Dim, Scalar>& out);

/// The support radii kernel.support() * h_j of a set's own smoothing lengths; InputError unless
/// the set has one positive finite h per particle (naming the first that is not).
template <int Dim, typename Scalar>
std::vector<Scalar> support_radii(const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel);

/// The neighbour lists an evaluation with this smoothing needs (every particle, or the targets).
template <int Dim, typename Scalar>
NeighborLists find_neighbors_for(const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel,
                                 const std::type_identity_t<Smoothing<Scalar>>& smoothing,
                                 std::span<const Index> targets = {});

}  // namespace mfv
