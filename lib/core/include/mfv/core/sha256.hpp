// SHA-256 (FIPS 180-4), for the integrity checksums of stored reference files.
#pragma once

#include <string>
#include <string_view>

namespace mfv {

/// The SHA-256 digest of the bytes, as 64 lowercase hexadecimal digits
/// (sha256("abc") = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad").
std::string sha256_hex(std::string_view bytes);

}  // namespace mfv
