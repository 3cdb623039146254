// Packed neighbours: the batch cspm's arithmetic without its candidate selection, a benchmark
// instrument (mfv/batch/batch.hpp describes the method).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/schemes/scheme.hpp"

#include <array>
#include <span>
#include <vector>

namespace mfv {

/// A benchmark instrument (`mfverify bench --sections bound`, docs/performance.md): targets'
/// neighbours gathered once, contiguously, as the batch cspm reads them (offsets x_j - x_i,
/// volumes, field values), each target's run padded to the vector lanes with zero volumes.
/// evaluate_packed() runs the batch cspm's arithmetic on it (the same lane sums, kernel
/// profile, solve and diagnostics) with no candidate selection at all: no windows, no distance
/// test, no lane without a neighbour except the padding of each target's last chunk. Its rate
/// bounds what any candidate selection could give the batch loop. Not an evaluator: the packed
/// offsets are only valid for the positions they were packed from.
template <int Dim, typename Scalar>
struct PackedNeighbors {
  std::vector<Index> targets;                 ///< the particles packed, in packing order
  std::vector<std::size_t> offsets;           ///< targets[t]'s run: [offsets[t], offsets[t + 1])
  std::vector<int> n_neighbors, n_same_side;  ///< per target, as in Diagnostics
  std::vector<Scalar> f_target;               ///< f_i per target
  std::array<std::vector<Scalar>, Dim> d;     ///< x_j - x_i per entry (padding: radius / 2 in x)
  std::vector<Scalar> volume, f;              ///< V_j and f_j per entry (padding: 0 and f_i)
  Scalar radius = 0;
};

/// Packs the neighbours (the lists of find_neighbors at radius) of the targets. Throws
/// InputError for a field or lists that do not belong to the particles, or a target out of range.
template <int Dim, typename Scalar>
PackedNeighbors<Dim, Scalar> pack_neighbors(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& lists,
                                            Scalar radius, std::span<const Index> targets,
                                            std::span<const Scalar> field);

/// cspm at the packed targets (Evaluation::targets = packed.targets), the batch cspm's
/// arithmetic. The packing must be of radius kernel.support() * h. threads <= 0: OpenMP's default.
template <int Dim, typename Scalar>
void evaluate_packed(const PackedNeighbors<Dim, Scalar>& packed, const Kernel& kernel, Scalar h, Scalar cond_max,
                     Evaluation<Dim, Scalar>& out, int threads = 0);

}  // namespace mfv
