// Shared helpers of the libFuzzer targets (tests/fuzz, docs/robustness.md "Fuzzing").
//
// Contract every target checks: a parser given arbitrary bytes either returns a value or throws
// mfv::InputError (bad input, exit 2). Any other exception, a crash, a hang, a leak or a
// sanitizer report is a finding: the harness aborts so that libFuzzer saves the input.
#pragma once

#include "mfv/core/error.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace mfv::fuzz {

/// Runs f; InputError is the expected outcome for bad input, anything else aborts.
template <typename F>
void expect_input_error_only(F&& f) {
  try {
    f();
  } catch (const InputError&) {
    // bad input, reported cleanly: exit 2 in mfverify
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception (would be an internal error, exit 4): %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: unexpected non-standard exception\n");
    std::abort();
  }
}

/// Runs f, which must not throw at all (a round trip of something already accepted): any
/// exception, InputError included, aborts with `what`.
template <typename F>
void expect_no_error(const char* what, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s: %s\n", what, e.what());
    std::abort();
  }
}

/// A per-process scratch directory (under TMPDIR or /tmp), created once, removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/mfv-fuzz.XXXXXX";
    if (!::mkdtemp(tmpl.data())) {
      std::perror("fuzz: mkdtemp");
      std::abort();
    }
    static const std::string kept = tmpl;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(kept, ec);
    });
    return std::filesystem::path(tmpl);
  }();
  return dir;
}

/// Writes bytes to NAME in the scratch directory (for readers that take a path) and returns
/// the path.
inline std::string write_scratch(const std::string& name, std::string_view bytes) {
  const auto path = (scratch_dir() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace mfv::fuzz
