// Bitwise identity of floating-point values; no Boost, so that the fuzz targets (which include it
// by relative path) can use the same definition as the test suites.
#pragma once

#include <cstring>
#include <cstddef>
#include <limits>

namespace mfv::test {

/// Whether a and b have the same bits, comparing only the bytes that hold the value (an x87 long
/// double occupies 16 bytes of which 10 are significant; the padding is garbage). NaNs with the
/// same bits compare equal; +0 and -0 do not.
template <typename S>
bool same_value_bits(S a, S b) {
  constexpr std::size_t n = std::numeric_limits<S>::digits == 64 ? 10 : sizeof(S);
  return std::memcmp(&a, &b, n) == 0;
}

}  // namespace mfv::test
