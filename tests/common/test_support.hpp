// Shared helpers of the test suites.
#pragma once

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace mfv::test {

/// Path of a file in the source tree.
inline std::string source_path(const std::string& relative) { return std::string(MFV_SOURCE_DIR) + "/" + relative; }

/// Bitwise identity of two arrays of floating-point values, comparing only the bytes that hold
/// the value (an x87 long double occupies 16 bytes of which 10 are significant; the padding is
/// garbage). NaNs with the same bits compare equal.
template <typename S>
bool same_bits(const std::vector<S>& a, const std::vector<S>& b) {
  constexpr std::size_t n = std::numeric_limits<S>::digits == 64 ? 10 : sizeof(S);
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], n) != 0) return false;
  return true;
}

}  // namespace mfv::test
