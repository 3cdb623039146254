// Number <-> text at full precision, locale-independent.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mfv {

/// Shortest decimal text that reads back (with parse_number) to exactly the same value, in
/// %g style ("231", "230.875", "16.3114754098360655738", "1.5e-07"). Non-finite values give
/// "nan", "inf" or "-inf".
template <typename Scalar>
std::string format_roundtrip(Scalar value);

/// %g-style text with a fixed number of significant digits.
template <typename Scalar>
std::string format_significant(Scalar value, int digits);

/// Strict parse of a whole string as a finite number in the scalar's precision: no leading or
/// trailing characters (callers trim whitespace), no NaN or infinity, no overflow. An optional
/// leading '+' is accepted. Returns nullopt on any failure.
template <typename Scalar>
std::optional<Scalar> parse_number(std::string_view text);

/// Strict parse of a whole string as a decimal integer that fits in a long.
std::optional<long> parse_integer(std::string_view text);

/// Text without leading and trailing spaces and tabs.
std::string_view trim(std::string_view text);

/// The comma-separated items of a text, each trimmed ("1, 2,3" -> "1", "2", "3"; "" -> one empty item).
std::vector<std::string> split_commas(const std::string& text);

}  // namespace mfv
