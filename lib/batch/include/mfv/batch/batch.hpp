// Batch evaluation of the pairwise-sum schemes over a whole particle set.
//
// sph, shepard and cspm need, per particle, only sums over its neighbours:
//   s0 = sum V w,  s1 = sum V w f,  g_b = sum V w'/q rho_b (f_j - f_i),
//   B_ab = sum V w'/q rho_a rho_b                       (rho = (x_j - x_i) / h, q = |rho|)
// so they are evaluated here without stencils, without virtual calls and without allocation
// per particle: the particles are put in cell order once (BatchGrid, the spatial sort and the
// neighbour structure in one), copied into structure-of-arrays form, and each particle's
// candidates are, in each of the 3^(Dim-1) adjacent rows of cells (sorted by x), the window
// |x_j - x_i| < radius + slack, filtered by the same strict
// test as find_neighbors (|x_j - x_i|^2 < radius^2). In double the candidate loop runs in
// explicit vectors of batch_lanes<double> (4 or 8, mfv/batch/lanes.hpp) doubles
// (std::experimental::simd: the vectorisation does not depend on the compiler's heuristics); each lane keeps its own partial sums, added in a fixed
// order at the end, so a particle's result depends only on the input, never on the thread
// count or the schedule (OpenMP over rows of cells).
//
// The operators are the ones of mfv/schemes/scheme.hpp (same outputs, same diagnostics); only
// the order of the sums differs, so the values agree with evaluate() to round-off (tested in
// tests/batch/test_batch.cpp). Singular: fewer neighbours than unknowns, a zero Shepard sum,
// or a gradient system whose 1-norm condition number exceeds 1 / (eps Dim) (the rank test of a
// pivoted LU at working precision); statuses are then classified against cond_max as in
// evaluate(). Not for interfaces: every neighbour is used (the schemes' N(i)); n_same_side is
// still counted from the sides.
//
// The module's headers, all included here: mfv/batch/lanes.hpp (the vector width),
// mfv/batch/grid.hpp (BatchGrid, the particles in cell order), mfv/batch/evaluate.hpp
// (evaluate_batch) and mfv/batch/packed.hpp (PackedNeighbors, evaluate_packed: a benchmark
// instrument).
#pragma once

#include "mfv/batch/evaluate.hpp"
#include "mfv/batch/grid.hpp"
#include "mfv/batch/lanes.hpp"
#include "mfv/batch/packed.hpp"
