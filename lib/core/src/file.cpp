#include "mfv/core/file.hpp"

#include "mfv/core/error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace mfv {

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ss.str();
}

void write_file_atomically(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0) throw InputError(path + ": cannot write: " + std::strerror(errno));
  const char* p = content.data();
  std::size_t left = content.size();
  bool ok = true;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  const int saved = errno;
  if (ok && ::fsync(fd) != 0) ok = false;
  if (::close(fd) != 0) ok = false;
  if (ok) {
    // mkstemp creates mode 0600; give the file the usual permissions (subject to umask).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(tmpl.c_str(), 0666 & ~mask);
    if (::rename(tmpl.c_str(), path.c_str()) == 0) return;
  }
  const int err = errno ? errno : saved;
  ::unlink(tmpl.c_str());
  throw InputError(path + ": cannot write: " + std::strerror(err));
}

std::string_view check_utf8_text(std::string_view text, const std::string& source) {
  const auto starts = [&](std::string_view bom) { return text.substr(0, bom.size()) == bom; };
  const auto refuse = [&](const std::string& what) {
    throw InputError::at(source, 1, "", what + ": expected UTF-8 (or ASCII) text; convert it, e.g. with iconv -t UTF-8");
  };
  using namespace std::string_view_literals;
  if (starts("\xFF\xFE\0\0"sv)) refuse("UTF-32 (little-endian) byte-order mark");
  if (starts("\0\0\xFE\xFF"sv)) refuse("UTF-32 (big-endian) byte-order mark");
  if (starts("\xFF\xFE"sv)) refuse("UTF-16 (little-endian) byte-order mark");
  if (starts("\xFE\xFF"sv)) refuse("UTF-16 (big-endian) byte-order mark");
  if (starts("\xEF\xBB\xBF"sv)) text.remove_prefix(3);
  long line = 1;
  std::size_t line_start = 0;
  for (std::size_t k = 0; k < text.size();) {
    const auto u = static_cast<unsigned char>(text[k]);
    if (u < 0x80) {
      if (u == '\n') {
        ++line;
        line_start = k + 1;
      }
      ++k;
      continue;
    }
    // Length and the allowed range of the second byte (RFC 3629: no overlong forms, no
    // surrogates, nothing above U+10FFFF).
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;
    if (u >= 0xC2 && u <= 0xDF) len = 2;
    else if (u == 0xE0) len = 3, lo = 0xA0;
    else if (u == 0xED) len = 3, hi = 0x9F;
    else if (u >= 0xE1 && u <= 0xEF) len = 3;
    else if (u == 0xF0) len = 4, lo = 0x90;
    else if (u >= 0xF1 && u <= 0xF3) len = 4;
    else if (u == 0xF4) len = 4, hi = 0x8F;
    bool ok = len > 0 && k + len <= text.size();
    for (std::size_t b = 1; ok && b < len; ++b) {
      const auto c = static_cast<unsigned char>(text[k + b]);
      ok = b == 1 ? (c >= lo && c <= hi) : (c >= 0x80 && c <= 0xBF);
    }
    if (!ok) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02X", u);
      throw InputError::at(source, line, "",
                           "invalid UTF-8 (byte " + std::string(byte) + " at column " + std::to_string(k - line_start + 1) +
                               "): expected UTF-8 (or ASCII) text");
    }
    k += len;
  }
  return text;
}

}  // namespace mfv
