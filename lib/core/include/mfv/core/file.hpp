// Whole-file reading and atomic writing.
#pragma once

#include <string>
#include <string_view>

namespace mfv {

/// The bytes of a file. Throws InputError("PATH: cannot read ...") when it cannot be opened.
std::string read_file(const std::string& path);

/// Writes content to path atomically: to a temporary file in the same directory, flushed, then
/// renamed over path. On any failure the temporary file is removed, path is left as it was, and
/// an InputError naming the path is thrown. Nothing half-written is ever left behind.
void write_file_atomically(const std::string& path, const std::string& content);

/// Checks that text is UTF-8 (ASCII included) and returns it without a UTF-8 byte-order mark.
/// A UTF-16 or UTF-32 byte-order mark, or a byte sequence that is not valid UTF-8 (overlong
/// forms and surrogates included), is an InputError "SOURCE:LINE: ..." naming the line, the
/// column (1-based, in bytes) and the byte.
std::string_view check_utf8_text(std::string_view text, const std::string& source);

}  // namespace mfv
