// The batch evaluators of sph, shepard and cspm over a whole particle set (mfv/batch/batch.hpp
// describes the method).
#pragma once

#include "mfv/batch/grid.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/schemes/scheme.hpp"

#include <span>
#include <string_view>

namespace mfv {

/// The schemes evaluate_batch() computes: sph, shepard, cspm.
bool batch_supports(std::string_view scheme);

/// Evaluates sph, shepard or cspm at every particle (Evaluation::targets = 0..n-1, values in
/// particle order). The grid must have radius kernel.support() * h. threads <= 0: OpenMP's
/// default. Throws InputError for an unsupported scheme, a field of the wrong size, a
/// non-positive h or a grid of another radius.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid,
                                       std::span<const Scalar> field, const Kernel& kernel, Scalar h,
                                       Scalar cond_max, int threads = 0);

/// The same into `out`, reusing its storage (repeated evaluations allocate nothing).
template <int Dim, typename Scalar>
void evaluate_batch(std::string_view scheme, const BatchGrid<Dim, Scalar>& grid, std::span<const Scalar> field,
                    const Kernel& kernel, Scalar h, Scalar cond_max, Evaluation<Dim, Scalar>& out, int threads = 0);

}  // namespace mfv
