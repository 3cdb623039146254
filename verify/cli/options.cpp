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

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.emplace_back(trim(std::string_view(text).substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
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
