// Packed neighbours (mfv/batch/packed.hpp): pack_neighbors() and the batch cspm's arithmetic on
// them (run_packed, evaluate_packed()).
// Definitions for the one translation unit of the batch loops, lib/batch/src/batch.cpp, which
// includes it and instantiates them (see there why the loops are one translation unit).
#pragma once

#include "finish.hpp"
#include "radial.hpp"
#include "simd.hpp"
#include "solve.hpp"
#include "sums.hpp"

#include "mfv/batch/lanes.hpp"
#include "mfv/batch/packed.hpp"
#include "mfv/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <omp.h>

namespace mfv {

namespace {

/// The batch cspm's arithmetic on packed neighbours (PackedNeighbors): the lane loop of
/// accumulate() without its distance test, then the same totals and finish().
template <typename Radial, int Dim, typename S>
void run_packed(const PackedNeighbors<Dim, S>& pk, S normalisation, S h, S cond_max, int threads,
                Evaluation<Dim, S>& ev) {
  constexpr int L = batch_lanes<S>;
  const std::size_t n_out = ev.outputs.size();
  const S inv_h = S(1) / h, inv_h2 = inv_h * inv_h;
  const S w_scale = normalisation / std::pow(h, Dim);
  const S* d[Dim];
  for (int a = 0; a < Dim; ++a) d[a] = pk.d[static_cast<std::size_t>(a)].data();
  const S* vol = pk.volume.data();
  const S* f = pk.f.data();
  const std::size_t n = pk.targets.size();
  // Blocks of L consecutive targets (one finish queue each in double): the same groups for
  // any thread count.
  const auto n_blocks = static_cast<long>((n + L - 1) / L);
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (long block = 0; block < n_blocks; ++block) {
    FinishQueue<Kind::cspm, Dim, S> queue(w_scale, h, cond_max, n_out);
    const auto first = static_cast<std::size_t>(block) * L;
    for (std::size_t t = first; t < std::min(n, first + L); ++t) {
      Sums<Dim, std::conditional_t<L == 1, S, VD>> acc;
      const S fi = pk.f_target[t];
      for (std::size_t k = pk.offsets[t]; k < pk.offsets[t + 1]; k += L) {
        if constexpr (L == 1) {
          S dk[Dim], r2 = 0;
          for (int a = 0; a < Dim; ++a) {
            dk[a] = d[a][k];
            r2 += dk[a] * dk[a];
          }
          add_neighbor<Radial>(acc, dk, r2, inv_h, vol[k], f[k], fi);
        } else {
          VD dl[Dim], r2 = 0;
          for (int a = 0; a < Dim; ++a) {
            dl[a] = load(d[a] + k);
            r2 += dl[a] * dl[a];
          }
          add_lanes<Radial>(acc, dl, r2, inv_h2, load(vol + k), load(f + k), fi);
        }
      }
      acc.icount = pk.n_neighbors[t];
      acc.isame = pk.n_same_side[t];
      queue.push(acc, ev.values.data() + t * n_out, &ev.diagnostics[t]);
    }
    queue.flush();
  }
}

}  // namespace

template <int Dim, typename Scalar>
PackedNeighbors<Dim, Scalar> pack_neighbors(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& lists,
                                            Scalar radius, std::span<const Index> targets,
                                            std::span<const Scalar> field) {
  const std::size_t n = particles.size();
  if (lists.size() != n) throw InputError("pack_neighbors: the neighbour lists do not belong to this particle set");
  if (field.size() != n) throw InputError("pack_neighbors: the field does not belong to this particle set");
  if (!(radius > Scalar(0)) || !std::isfinite(radius)) throw InputError("pack_neighbors: the radius must be positive and finite");
  constexpr std::size_t L = batch_lanes<Scalar>;
  PackedNeighbors<Dim, Scalar> pk;
  pk.radius = radius;
  pk.targets.assign(targets.begin(), targets.end());
  pk.offsets.reserve(targets.size() + 1);
  pk.offsets.push_back(0);
  for (const Index i : targets) {
    if (i >= n) throw InputError("pack_neighbors: target " + std::to_string(i) + " is not a particle (n = " + std::to_string(n) + ")");
    const auto nb = lists.of(i);
    const std::size_t padded = (nb.size() + L - 1) / L * L;
    int same = 0;
    for (std::size_t k = 0; k < padded; ++k) {
      const bool real = k < nb.size();
      const Index j = real ? nb[k] : i;
      for (int a = 0; a < Dim; ++a)
        pk.d[static_cast<std::size_t>(a)].push_back(real ? particles.positions[j][a] - particles.positions[i][a]
                                                          : a == 0 ? radius / 2 : Scalar(0));
      pk.volume.push_back(real ? particles.volumes[j] : Scalar(0));
      pk.f.push_back(field[j]);
      same += real && particles.sides[j] == particles.sides[i] ? 1 : 0;
    }
    pk.offsets.push_back(pk.volume.size());
    pk.n_neighbors.push_back(static_cast<int>(nb.size()));
    pk.n_same_side.push_back(same);
    pk.f_target.push_back(field[i]);
  }
  return pk;
}

template <int Dim, typename Scalar>
void evaluate_packed(const PackedNeighbors<Dim, Scalar>& packed, const Kernel& kernel, Scalar h, Scalar cond_max,
                     Evaluation<Dim, Scalar>& ev, int threads) {
  if (!(h > Scalar(0)) || !std::isfinite(h)) throw InputError("h must be positive and finite");
  if (packed.radius != Scalar(kernel.support()) * h)
    throw InputError("evaluate_packed: the neighbours were packed for another radius than support * h");
  check_kernel_supports(kernel, 1, "cspm");
  ev.outputs = batch_outputs<Dim>(Kind::cspm);
  ev.targets = packed.targets;
  ev.values.resize(packed.targets.size() * ev.outputs.size());  // every entry is written
  ev.diagnostics.resize(packed.targets.size());
  const Scalar norm = kernel.normalisation<Dim, Scalar>();
  kernel.visit([&](auto k) { run_packed<Radial<decltype(k), Dim, Scalar>>(packed, norm, h, cond_max, threads, ev); });
}

}  // namespace mfv
