#include "mfv/core/format.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>
#include <string>
#include <system_error>
#include <type_traits>

namespace mfv {

namespace {

template <typename Scalar>
std::string printf_g(Scalar value, int digits) {
  char buf[64];
  int n = 0;
  if constexpr (std::is_same_v<Scalar, long double>)
    n = std::snprintf(buf, sizeof buf, "%.*Lg", digits, value);
  else
    n = std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(value));
  return std::string(buf, static_cast<std::size_t>(n));
}

}  // namespace

template <typename Scalar>
std::string format_significant(Scalar value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return printf_g(value, digits);
}

template <typename Scalar>
std::string format_roundtrip(Scalar value) {
  if (!std::isfinite(value)) return format_significant(value, 1);
  // Round-trip is monotone in the number of digits (more correctly rounded digits are never
  // farther from the value), so the shortest round-tripping precision can be bisected.
  int lo = 1, hi = std::numeric_limits<Scalar>::max_digits10;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    const auto back = parse_number<Scalar>(printf_g(value, mid));
    if (back && *back == value)
      hi = mid;
    else
      lo = mid + 1;
  }
  // %g switches to an exponent when the exponent reaches the precision ("1e+02" for 100 at one
  // digit): print such a value in full while the digits before the point fit the scalar's
  // round-trip digits (100, 2500), which only adds correctly rounded digits.
  std::string text = printf_g(value, lo);
  if (const auto e = text.find("e+"); e != std::string::npos) {
    const int exponent = std::atoi(text.c_str() + e + 2);
    if (exponent < std::numeric_limits<Scalar>::max_digits10) text = printf_g(value, std::max(lo, exponent + 1));
  }
  return text;
}

template <typename Scalar>
std::optional<Scalar> parse_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;  // "+-5": one sign at most
  }
  if (text.empty()) return std::nullopt;
  // from_chars accepts "inf"/"nan" spellings: reject anything that is not a plain decimal.
  const char c0 = text.front();
  if (!(c0 == '-' || c0 == '.' || (c0 >= '0' && c0 <= '9'))) return std::nullopt;
  Scalar value{};
  if constexpr (std::is_same_v<Scalar, long double>) {
    // libstdc++ 12's from_chars(long double) goes through strtold and calls strlen on the
    // caller's pointer: on a view that is not NUL-terminated it reads past the end (found by
    // tests/fuzz/fuzz_number: an ASan heap-buffer-overflow). Parse a NUL-terminated copy.
    char small[64];
    std::string large;
    const char* first = small;
    if (text.size() < sizeof small) {
      text.copy(small, text.size());
      small[text.size()] = '\0';
    } else {
      large.assign(text);
      first = large.c_str();
    }
    const auto [end, ec] = std::from_chars(first, first + text.size(), value);
    if (ec != std::errc{} || end != first + text.size()) return std::nullopt;
  } else {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  }
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long> parse_integer(std::string_view text) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;  // "+-5": one sign at most
  }
  if (text.empty()) return std::nullopt;
  long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return text.substr(first, last - first + 1);
}

template std::string format_roundtrip<double>(double);
template std::string format_roundtrip<long double>(long double);
template std::string format_significant<double>(double, int);
template std::string format_significant<long double>(long double, int);
template std::optional<float> parse_number<float>(std::string_view);
template std::optional<double> parse_number<double>(std::string_view);
template std::optional<long double> parse_number<long double>(std::string_view);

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

}  // namespace mfv
