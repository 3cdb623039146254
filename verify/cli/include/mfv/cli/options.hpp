// What every command of mfverify shares: its exit codes, the parsing of option values, where it
// writes, and where it finds MFVerify's data files.
#pragma once

#include "mfv/core/format.hpp"

#include "mfv/core/types.hpp"

#include <string>
#include <vector>

namespace mfv::cli {

/// The exit codes of every command; the only ones mfverify returns.
namespace exit_code {
inline constexpr int ok = 0;                 ///< every check passed
inline constexpr int check_failed = 1;       ///< a check failed
inline constexpr int bad_input = 2;          ///< bad usage or bad input (the message names the file, line, field)
inline constexpr int numerical_failure = 3;  ///< a numerical failure (e.g. a singular system) reported per particle
}  // namespace exit_code

/// Parses a number given on the command line at long double precision; InputError naming the
/// option otherwise.
Real parse_option_number(const std::string& option, const std::string& text);

/// The comma-separated items of an option value, each trimmed (mfv/core/format.hpp).
using mfv::split_commas;

/// Writes text to a file atomically, or to stdout for "-" or "".
void write_output(const std::string& path, const std::string& text);

/// A data file of MFVerify (suites, references) by its path relative to the source tree: in the
/// installed tree (PREFIX/share/mfverify/...) when this mfverify is installed, else in the sources.
std::string data_path(const std::string& relative);

/// The plugin of built-in mutants, installed or in the build tree.
std::string mutants_plugin_path();

}  // namespace mfv::cli
