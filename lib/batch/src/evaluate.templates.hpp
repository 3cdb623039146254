// The batch evaluators (mfv/batch/evaluate.hpp): the candidate loop (accumulate), the row
// driver (run) and evaluate_batch().
// Definitions for the one translation unit of the batch loops, lib/batch/src/batch.cpp, which
// includes it and instantiates them (see there why the loops are one translation unit).
#pragma once

#include "finish.hpp"
#include "radial.hpp"
#include "simd.hpp"
#include "solve.hpp"
#include "sums.hpp"

#include "mfv/batch/evaluate.hpp"
#include "mfv/batch/lanes.hpp"
#include "mfv/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <omp.h>

namespace mfv {

namespace {

/// Accumulates the candidates at sorted positions [begin, end) into the sums.
template <typename Radial, int Dim, typename S>
[[gnu::flatten]] inline void accumulate(const S* const* x, const double* const* xd, const S* vol, const S* f,
                                        const int* side, std::size_t begin, std::size_t end, const S* xi,
                                        const double* xid, S fi, int si, S inv_h, S r2_max, double r2_max_d,
                                        Sums<Dim, std::conditional_t<std::is_same_v<S, double>, VD, S>>& acc) {
  if constexpr (!std::is_same_v<S, double>) {
    // Long double: a branch-free prefilter in double (coordinates relative to the box corner,
    // xd) keeps the candidates within radius + slack, then the exact test in the scalar.
    std::size_t kept[256];
    for (std::size_t chunk = begin; chunk < end; chunk += 256) {
      const std::size_t stop = std::min(end, chunk + 256);
      std::size_t m = 0;
      for (std::size_t p = chunk; p < stop; ++p) {
        double r2d = 0;
        for (int a = 0; a < Dim; ++a) {
          const double da = xd[a][p] - xid[a];
          r2d += da * da;
        }
        kept[m] = p;
        m += r2d < r2_max_d ? 1 : 0;
      }
      for (std::size_t c = 0; c < m; ++c) {
        const std::size_t p = kept[c];
        S d[Dim], r2 = 0;
        for (int a = 0; a < Dim; ++a) {
          d[a] = x[a][p] - xi[a];
          r2 += d[a] * d[a];
        }
        if (!(r2 < r2_max)) continue;
        add_neighbor<Radial>(acc, d, r2, inv_h, vol[p], f[p], fi);
        ++acc.icount;
        acc.isame += side[p] == si ? 1 : 0;
      }
    }
  } else {
    // Chunks of vector_lanes candidates (the arrays are padded past the last particle); the lanes
    // past `end` or at |x_j - x_i| >= radius carry a zero volume.
    const double inv_h2 = inv_h * inv_h;
    const VD lane([](int l) { return double(l); });
    for (std::size_t k = begin; k < end; k += vector_lanes) {
      VD d[Dim], r2 = 0;
      for (int a = 0; a < Dim; ++a) {
        d[a] = load(x[a] + k) - xi[a];
        r2 += rounded_square(d[a]);
      }
      const auto in = (lane < double(end - k)) && (r2 < r2_max);
      // A chunk with no neighbour in it skips the square roots and divisions.
      if (stdx::none_of(in)) continue;
      // The lanes without a neighbour get V = 0 and f = f_i: they add exact zeros whatever the
      // candidate's values (an f_j - f_i that overflows would otherwise give 0 * inf = NaN).
      VD v = load(vol + k), fj = load(f + k);
#ifdef MFV_SIMD_WHERE_IS_BROKEN
      v = pick(in, v, VD(0.0));
      fj = pick(in, fj, VD(fi));
#else
      stdx::where(!in, v) = 0.0;
      stdx::where(!in, fj) = fi;
#endif
      add_lanes<Radial>(acc, d, r2, inv_h2, v, fj, fi);
      acc.icount += stdx::popcount(in);
      const VD sides = stdx::static_simd_cast<VD>(VI(side + k, stdx::element_aligned));
      acc.isame += stdx::popcount(in && (sides == double(si)));
    }
  }
}

template <Kind K, typename Radial, int Dim, typename S>
void run(const BatchGrid<Dim, S>& grid, const std::vector<S>& f_sorted, S normalisation, S h, S cond_max, int threads,
         Evaluation<Dim, S>& ev) {
  constexpr int L = batch_lanes<S>;
  // (a constant: the copy of each particle's outputs from the buffer below is then a few moves)
  constexpr std::size_t n_out = n_outputs<K, Dim>;
  if (ev.outputs.size() != n_out) throw std::logic_error("batch evaluation: the outputs are not batch_outputs()");
  const S inv_h = S(1) / h, r2_max = grid.radius() * grid.radius();
  const S w_scale = normalisation / std::pow(h, Dim);
  const S* x[Dim];
  const double* xd[Dim];
  for (int a = 0; a < Dim; ++a) {
    x[a] = grid.x(a).data();
    xd[a] = grid.x_double(a).data();
  }
  const double r2_max_d = grid.prefilter_radius() * grid.prefilter_radius();
  const S* vol = grid.volume().data();
  const S* f = f_sorted.data();
  const int* side = grid.side().data();
  const auto order = grid.order();
  const int n_threads = threads > 0 ? threads : omp_get_max_threads();
  // Targets row by row (a row of cells: all x at one y, z), in ascending x; the candidates in
  // each adjacent row are the window |x_j - x_i| < W of that row (W: the radius plus a slack
  // covering the rounding of the comparison), found by two pointers that only move forward.
  const auto& rows = grid.rows();
  const double* xw = grid.x_window();
  const double window = grid.window_radius();
  const auto n_rows = static_cast<long>(rows.size());
  // Each row is finished block by block. Where the caller's numbering puts a block's targets
  // far apart in ev (a lattice numbered x-major, as bench/pysph_compare.py numbers it, or
  // shuffled particles), finishing straight into ev would scatter the stores through the
  // evaluation loop: such a block is finished into a buffer of the thread (it stays in L2) and
  // copied to ev in a loop of its own. Where the targets' places lie within direct_span of each
  // other (a few sequential streams, as for a lattice numbered along x in rows of up to a few
  // thousand), the block is finished straight into ev, where the writes overlap the arithmetic
  // (docs/performance.md has the figures). The same bits either way. block: a multiple of the
  // lanes, so that the queue is empty after a full block.
  constexpr std::size_t block = 2048, direct_span = 8 * block;
  static_assert(block % static_cast<std::size_t>(L) == 0);
  std::size_t longest = 0;
  for (const auto& row : rows) longest = std::max(longest, row.end - row.begin);
  const std::size_t buffered = std::min(longest, block);
  // (allocated here: an allocation that throws inside the parallel region would terminate)
  std::vector<S> buffer_values(static_cast<std::size_t>(n_threads) * buffered * n_out);
  std::vector<Diagnostics<S>> buffer_diagnostics(static_cast<std::size_t>(n_threads) * buffered);
#pragma omp parallel num_threads(n_threads)
  {
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    S* const block_values = buffer_values.data() + thread * buffered * n_out;
    Diagnostics<S>* const block_diagnostics = buffer_diagnostics.data() + thread * buffered;
#pragma omp for schedule(dynamic, 1)
    for (long rr = 0; rr < n_rows; ++rr) {
      const auto& row = rows[static_cast<std::size_t>(rr)];
      constexpr int max_rows = Dim == 1 ? 1 : Dim == 2 ? 3 : 9;
      std::size_t lo[max_rows] = {}, hi[max_rows] = {}, end_of[max_rows] = {};
      int n_cand = 0;
      const long long z0 = Dim > 2 ? -1 : 0, y0 = Dim > 1 ? -1 : 0;
      for (long long dz = z0; dz <= -z0; ++dz)
        for (long long dy = y0; dy <= -y0; ++dy) {
          const auto [b, e] = grid.cells().row(row.y + dy, row.z + dz);
          if (b >= e) continue;
          lo[n_cand] = hi[n_cand] = b;
          end_of[n_cand++] = e;
        }
      FinishQueue<K, Dim, S> queue(w_scale, h, cond_max, n_out);
      for (std::size_t first = row.begin; first < row.end; first += block) {
        const std::size_t last = std::min(row.end, first + block);
        Index lowest = order[first], highest = order[first];
        for (std::size_t p = first + 1; p < last; ++p) {
          lowest = std::min(lowest, order[p]);
          highest = std::max(highest, order[p]);
        }
        const bool direct = highest - lowest < direct_span;
        for (std::size_t p = first; p < last; ++p) {
          S xi[Dim];
          double xid[Dim] = {};
          for (int a = 0; a < Dim; ++a) {
            xi[a] = x[a][p];
            if constexpr (L == 1) xid[a] = xd[a][p];
          }
          const double left = xw[p] - window, right = xw[p] + window;
          Sums<Dim, std::conditional_t<L == 1, S, VD>> acc;
          for (int k = 0; k < n_cand; ++k) {
            while (lo[k] < end_of[k] && !(xw[lo[k]] > left)) ++lo[k];
            if (hi[k] < lo[k]) hi[k] = lo[k];
            while (hi[k] < end_of[k] && xw[hi[k]] < right) ++hi[k];
            if (lo[k] < hi[k])
              accumulate<Radial, Dim, S>(x, xd, vol, f, side, lo[k], hi[k], xi, xid, f[p], side[p], inv_h, r2_max, r2_max_d,
                                         acc);
          }
          const std::size_t q = p - first, i = order[p];
          if (direct)
            queue.push(acc, ev.values.data() + i * n_out, &ev.diagnostics[i]);
          else
            queue.push(acc, block_values + q * n_out, block_diagnostics + q);
        }
        queue.flush();
        if (direct) continue;
        // The places 32 targets ahead prefetched for writing: the x-major lattice's copy touches
        // a new cache line of ev for every second or third target, and without the prefetch
        // those misses are taken one after the other. Here, not in the evaluation loop, where a
        // prefetch competes with the candidates' loads (docs/performance.md has the figures).
        constexpr std::size_t ahead = 32;
        for (std::size_t p = first; p < last; ++p) {
          if (p + ahead < last) {
            const std::size_t next = order[p + ahead];
            __builtin_prefetch(ev.values.data() + next * n_out, 1, 3);
            __builtin_prefetch(&ev.diagnostics[next], 1, 3);
          }
          const std::size_t i = order[p], q = p - first;
          std::copy_n(block_values + q * n_out, n_out, ev.values.data() + i * n_out);
          ev.diagnostics[i] = block_diagnostics[q];
        }
      }
    }
  }
}

}  // namespace

template <int Dim, typename Scalar>
void evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid, std::span<const Scalar> field,
                    const Kernel& kernel, Scalar h, Scalar cond_max, Evaluation<Dim, Scalar>& ev, int threads) {
  if (!batch_supports(scheme))
    throw InputError("batch evaluation: scheme '" + std::string(scheme) + "' is not one of sph, shepard, cspm");
  if (!(h > Scalar(0)) || !std::isfinite(h)) throw InputError("h must be positive and finite");
  if (field.size() != grid.size()) throw InputError("batch evaluation: the field does not belong to this particle set");
  if (grid.radius() != Scalar(kernel.support()) * h)
    throw InputError("batch evaluation: the grid was built for another radius than support * h");
  const Kind kind = scheme == "sph" ? Kind::sph : scheme == "shepard" ? Kind::shepard : Kind::cspm;
  check_kernel_supports(kernel, kind == Kind::shepard ? 0 : 1, std::string(scheme));
  const std::size_t n = grid.size();
  ev.outputs = batch_outputs<Dim>(kind);
  ev.targets.resize(n);
  for (std::size_t i = 0; i < n; ++i) ev.targets[i] = static_cast<Index>(i);
  ev.values.resize(n * ev.outputs.size());  // every entry is written below
  ev.diagnostics.resize(n);
  thread_local std::vector<Scalar> scratch;  // the field in cell order, reused across calls
  std::vector<Scalar>& f_sorted = scratch;    // (a plain reference: shared by the threads below)
  f_sorted.resize(n + static_cast<std::size_t>(batch_lanes<Scalar>));
  const auto order = grid.order();
  Scalar* fs = f_sorted.data();
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
  for (std::size_t p = 0; p < n; ++p) fs[p] = field[order[p]];
  std::fill(f_sorted.begin() + static_cast<std::ptrdiff_t>(n), f_sorted.end(), Scalar(0));
  const Scalar norm = kernel.normalisation<Dim, Scalar>();
  kernel.visit([&](auto k) {
    using R = Radial<decltype(k), Dim, Scalar>;
    switch (kind) {
      case Kind::sph: run<Kind::sph, R>(grid, f_sorted, norm, h, cond_max, threads, ev); break;
      case Kind::shepard: run<Kind::shepard, R>(grid, f_sorted, norm, h, cond_max, threads, ev); break;
      case Kind::cspm: run<Kind::cspm, R>(grid, f_sorted, norm, h, cond_max, threads, ev); break;
    }
  });
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid,
                                       std::span<const Scalar> field, const Kernel& kernel, Scalar h,
                                       Scalar cond_max, int threads) {
  Evaluation<Dim, Scalar> ev;
  evaluate_batch(scheme, grid, field, kernel, h, cond_max, ev, threads);
  return ev;
}

}  // namespace mfv
