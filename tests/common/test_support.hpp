// Shared helpers of the test suites.
#pragma once

#include "same_bits.hpp"

#include "mfv/core/error.hpp"

#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace mfv::test {

/// A fresh directory under the system's temporary directory, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& name = "tmp")
      : path(std::filesystem::temp_directory_path() / ("mfv-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

/// Path of a file in the source tree.
inline std::string source_path(const std::string& relative) { return std::string(MFV_SOURCE_DIR) + "/" + relative; }

/// Bitwise identity of two arrays of floating-point values, element by element
/// (same_value_bits()).
template <typename S>
bool same_bits(const std::vector<S>& a, const std::vector<S>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_value_bits(a[k], b[k])) return false;
  return true;
}

/// f() throws an InputError whose message contains `text`.
template <typename F>
void expect_input_error(F&& f, const std::string& text) {
  try {
    f();
    BOOST_ERROR("no InputError (expected one containing '" + text + "')");
  } catch (const InputError& e) {
    BOOST_TEST_CONTEXT(e.what()) BOOST_TEST(std::string(e.what()).find(text) != std::string::npos);
  }
}

}  // namespace mfv::test
