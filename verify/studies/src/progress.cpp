#include "mfv/verify/studies/convergence.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include <unistd.h>

namespace mfv::verify {

Progress progress_bar() {
  // On a terminal the bar is redrawn in place (at most every 2 %); in a log, one line per level.
  const bool tty = isatty(fileno(stderr)) != 0;
  auto last = std::make_shared<int>(-1);
  return [tty, last](int level, int levels, double fraction) {
    const int percent = static_cast<int>(fraction * 100 + 0.5);
    if (!tty) {
      if (fraction >= 1) std::fprintf(stderr, "  level %d/%d done\n", level + 1, levels);
      return;
    }
    const int key = level * 1000 + percent / 2;
    if (key == *last && fraction < 1) return;
    *last = key;
    const int width = 30, filled = static_cast<int>(fraction * width + 0.5);
    std::fprintf(stderr, "\r  level %d/%d [%s%s] %3d%%", level + 1, levels, std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '-').c_str(), percent);
    if (fraction >= 1) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

}  // namespace mfv::verify
