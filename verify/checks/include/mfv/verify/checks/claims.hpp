// What a scheme under test claims: the polynomial degree it reproduces per output, and whether
// it reproduces a different polynomial on each side of an interface.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/classes.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// A scheme's claims after the suite's overrides.
template <int Dim>
struct Claims {
  std::vector<int> degree;  ///< per output, for one polynomial (or per side when piecewise)
  bool piecewise = false;
  /// The claim that applies to a class for piecewise test fields: at interface particles only a
  /// scheme that claims piecewise reproduction promises anything.
  int for_class(std::size_t output, ParticleClass c) const {
    return c == ParticleClass::interface && !piecewise ? -1 : degree[output];
  }
};

/// The scheme's own claims, overridden by the suite's [[scheme]] entry when given. InputError
/// for a claim on a derivative the scheme does not output in this dimension.
template <int Dim>
Claims<Dim> claims_of(const Scheme<Dim, Real>& scheme, const SchemeSpec* spec);

/// The claims of an operator's columns (mfv/schemes/operator.hpp) computed from the scheme's
/// outputs: the claim the suite's [[scheme]] entry gives by the column's name ("lap", "div",
/// "curl"), else the lowest claim of the outputs the column reads (each the entry's claim by the
/// output's name, else the scheme's).
template <int Dim>
Claims<Dim> column_claims(const std::vector<OperatorColumn>& columns, const Scheme<Dim, Real>& scheme, const SchemeSpec* spec);

/// Whether a name is a column of an operator other than the derivatives in this dimension (lap,
/// div, curl in 2D, curl_x, curl_y, curl_z in 3D): a [[scheme]] entry may claim it.
template <int Dim>
bool is_operator_column(const std::string& name);

}  // namespace mfv::verify
