// Operators beyond partial derivatives (docs/mathematics.md, "Operators"): what `--operator`
// selects, and how its columns are formed from a scheme's outputs.
//
//   derivatives  every output of the scheme (value and D^a f in canonical order; a pair-form
//                scheme's own operator, e.g. brookshaw's lap)
//   gradient     d_x[, d_y, d_z]
//   laplacian    lap: the scheme's own Laplacian output, else the trace of its second derivatives
//   divergence   div = sum_c D_c u_c of a vector field (one field per component)
//   curl         2D curl = D_x v - D_y u; 3D curl_x, curl_y, curl_z
//
// Divergence and curl apply the scheme to each component and combine its first derivatives, so a
// scheme with first derivatives offers them all; for sph, div = sum_j V_j (u_j - u_i) . grad_i W_ij.
#pragma once

#include "mfv/core/output.hpp"
#include "mfv/schemes/scheme.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mfv {

enum class Operator { derivatives, gradient, laplacian, divergence, curl };

/// derivatives, gradient, laplacian, divergence, curl.
std::vector<std::string> operator_names();
/// InputError naming the known operators for another word.
Operator parse_operator(std::string_view word);
const char* to_string(Operator op);
/// What a scheme must output to offer op ("the first derivatives", ...); empty for the derivatives.
std::string operator_needs(Operator op);
/// Field components the operator takes: Dim for divergence and curl, else 1.
int operator_components(Operator op, int dim);

/// One column of an operator: sum_t coefficient_t * (output `output` of the scheme applied to
/// component `component` of the field).
struct OperatorColumn {
  struct Term {
    int component = 0;
    std::size_t output = 0;
    int coefficient = 1;
  };
  std::string name;
  std::vector<Term> terms;
};

/// The columns of op from a scheme's outputs. UnsupportedError naming the scheme, the operator
/// and the scheme's outputs when it lacks what op needs (and for curl in 1D).
template <int Dim>
std::vector<OperatorColumn> operator_columns(const std::string& scheme, const std::vector<Output<Dim>>& outputs, Operator op);

/// Whether op of the built-in `name` is a scheme of its own rather than columns of name's outputs:
/// (sph, laplacian), sph's own Laplacian sum_j V_j (f_j - f_i) lap W_ij.
bool separate_operator_scheme(std::string_view name, Operator op);

/// The column names of op in Dim whatever the scheme: lap; div; curl (2D) or curl_x, curl_y,
/// curl_z (3D), none for the curl in 1D; d_x[, d_y, d_z] for the gradient; none for the
/// derivatives (a scheme's own outputs).
template <int Dim>
std::vector<std::string> operator_column_names(Operator op);

/// The built-in scheme that computes op: make_scheme(name), or the separate one
/// (separate_operator_scheme).
template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_operator_scheme(std::string_view name, Operator op);

/// The columns from the scheme's evaluations of each component (per_component[c]: the same
/// targets): an Evaluation whose outputs are the columns (named, no terms), a column NaN where a
/// component it reads is NaN, the diagnostics the worst over the components (the same stencil
/// for every component: n_neighbors and cond agree). std::invalid_argument when the evaluations
/// do not match the columns.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> combine_operator(const std::vector<OperatorColumn>& columns,
                                         const std::vector<Evaluation<Dim, Scalar>>& per_component);

/// Evaluates the scheme on each component field (fields: one column name per component) and
/// combines the columns. InputError when the number of fields is not the columns' component
/// count or a field column is missing.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_operator(const Scheme<Dim, Scalar>& scheme, const std::vector<OperatorColumn>& columns,
                                          const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                                          const Kernel& kernel, Scalar h, const std::vector<std::string>& fields,
                                          const EvaluationRequest& request, Scalar cond_max);

/// The number of components the columns read (1 + the largest component index).
int column_components(const std::vector<OperatorColumn>& columns);

}  // namespace mfv
