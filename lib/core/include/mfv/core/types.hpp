// Basic vocabulary types of the reference library.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string_view>

namespace mfv {

/// A point or vector in Dim dimensions (Dim = 1, 2, 3), components of type Scalar.
template <int Dim, typename Scalar>
using Vec = Eigen::Matrix<Scalar, Dim, 1>;

/// The reference scalar: the type in which the reference library computes and stores its
/// results (stored references, `eval`'s default precision). Templates take any `Scalar`;
/// `Real` is the one the harness judges against.
using Real = long double;

/// Particle index. 32 bits: particle sets beyond 4e9 particles are out of scope.
using Index = std::uint32_t;

/// Facts about a scalar type that the tolerance policy and the output need.
template <typename Scalar>
struct ScalarTraits {
  /// Machine epsilon (spacing of the scalar at 1).
  static constexpr Scalar epsilon() { return std::numeric_limits<Scalar>::epsilon(); }
  /// Significant decimal digits needed to round-trip any value (max_digits10).
  static constexpr int roundtrip_digits = std::numeric_limits<Scalar>::max_digits10;
  /// Bits of mantissa.
  static constexpr int mantissa_bits = std::numeric_limits<Scalar>::digits;
};

/// Human-readable name of the scalar: "double" or "long double".
template <typename Scalar>
constexpr std::string_view scalar_name();
template <>
constexpr std::string_view scalar_name<double>() { return "double"; }
template <>
constexpr std::string_view scalar_name<long double>() { return "long double"; }

}  // namespace mfv
