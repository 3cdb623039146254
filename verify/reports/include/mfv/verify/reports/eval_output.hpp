// The output of `mfverify eval` (docs/formats.md).
#pragma once

#include "mfv/particles/columns.hpp"
#include "mfv/schemes/scheme.hpp"

#include <string>

namespace mfv::verify {

/// CSV: index,value,d_x,...,n_neighbors,n_same_side,cond,status. Values in their shortest
/// round-trip form (digits = 0) or with `digits` significant digits; cond with 6 significant
/// digits. A particle whose status is not ok gets empty value cells: never a number. With a
/// fallback chain (ev.fallback_schemes not empty) a last column 'fallback' names the scheme that
/// gave a particle's values (empty: the scheme's own), and the cells of the derivatives that
/// scheme does not estimate are empty.
template <int Dim, typename Scalar>
std::string format_evaluation_csv(const Evaluation<Dim, Scalar>& ev, int digits);

/// The output as the columns of a VTK XML or HDF5 file (eval --out X.vtu, X.h5): the targets'
/// positions x [, y [, z]], index, the value columns (NaN where the CSV's cell is empty),
/// n_neighbors, n_same_side, cond, status (0 ok, 1 ill-conditioned, 2 singular) and, with a
/// fallback chain, fallback (0 the scheme's own, k the k-th scheme of the chain).
template <int Dim, typename Scalar>
ParticleColumns evaluation_columns(const Evaluation<Dim, Scalar>& ev, const std::vector<Vec<Dim, Scalar>>& positions);

/// One line per particle that is not ok (at most max_lines, then a count of the rest):
/// "particle 11: singular (2 particles in the neighbour subset for 3 unknowns)".
template <int Dim, typename Scalar>
std::string describe_failures(const Evaluation<Dim, Scalar>& ev, std::size_t max_lines);

/// One line per particle evaluated by a fallback (at most max_lines, then a count of the rest):
/// "particle 9: singular (2 particles in the neighbour subset for 3 unknowns); rdsph1, cond 1.5".
template <int Dim, typename Scalar>
std::string describe_fallbacks(const Evaluation<Dim, Scalar>& ev, std::size_t max_lines);

}  // namespace mfv::verify
