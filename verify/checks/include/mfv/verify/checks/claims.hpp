// What a scheme under test claims: the polynomial degree it reproduces per output, and whether
// it reproduces a different polynomial on each side of an interface.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/classes.hpp"
#include "mfv/verify/suite/suite.hpp"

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

}  // namespace mfv::verify
