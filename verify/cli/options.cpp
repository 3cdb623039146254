#include "mfv/cli/options.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <cstdio>
#include <string_view>

namespace mfv::cli {

Real parse_option_number(const std::string& option, const std::string& text) {
  const auto v = parse_number<Real>(trim(text));
  if (!v) throw InputError("option " + option + ": expected a finite number, got '" + text + "'");
  return *v;
}

void write_output(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return;
  }
  write_file_atomically(path, text);
}

}  // namespace mfv::cli
