#include "mfv/core/error.hpp"

namespace mfv {

InputError InputError::at(const std::string& file, long line, const std::string& column,
                          const std::string& what) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!column.empty()) msg += "column '" + column + "': ";
  msg += what;
  return InputError(msg);
}

}  // namespace mfv
