// Error types. The library throws; the command line turns them into messages and exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace mfv {

/// Bad input: a malformed file, an unknown name, an invalid parameter. The message names the
/// file, line and field where they are known. The command line exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;

  /// "FILE:LINE: column 'NAME': WHAT" (line 0 omits the line, an empty column omits the column).
  static InputError at(const std::string& file, long line, const std::string& column,
                       const std::string& what);
};

/// A request the library understands but refuses for a mathematical reason (for example
/// third-order moment matching with a kernel whose third derivatives are discontinuous).
/// Also exit code 2: it is a bad combination of inputs, not a numerical failure.
class UnsupportedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mfv
