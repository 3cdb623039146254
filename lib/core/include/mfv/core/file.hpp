// Whole-file reading and atomic writing.
#pragma once

#include <string>

namespace mfv {

/// The bytes of a file. Throws InputError("PATH: cannot read ...") when it cannot be opened.
std::string read_file(const std::string& path);

/// Writes content to path atomically: to a temporary file in the same directory, flushed, then
/// renamed over path. On any failure the temporary file is removed, path is left as it was, and
/// an InputError naming the path is thrown. Nothing half-written is ever left behind.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace mfv
