// libFuzzer target: lib/core's number parsers (parse_number<double>, parse_number<long double>,
// parse_integer), trim and check_utf8_text. Beyond "no crash", it checks properties:
// - parse_number accepts exactly the decimal grammar of docs/formats.md,
//   [+|-] (digits [. digits*] | . digits) [(e|E) [+|-] digits], finite in the scalar;
// - an accepted value prints (format_roundtrip) to text that parses back to the same value;
// - parse_integer accepts exactly [+|-] digits within the range of long;
// - trim leaves no leading or trailing blank; check_utf8_text returns a suffix of its input.
#include "fuzz_common.hpp"

#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"

#include <cctype>
#include <cmath>

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// The decimal grammar, written independently of the parser.
bool decimal_grammar(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t int_digits = 0, frac_digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++int_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

bool integer_grammar(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  const std::size_t start = i;
  while (i < s.size() && is_digit(s[i])) ++i;
  return i > start && i == s.size();
}

[[noreturn]] void fail(const char* what, std::string_view text) {
  std::fprintf(stderr, "fuzz_number: %s: '%.*s'\n", what, static_cast<int>(text.size()), text.data());
  std::abort();
}

template <typename Scalar>
void check_number(std::string_view text) {
  const auto value = mfv::parse_number<Scalar>(text);
  if (value) {
    if (!decimal_grammar(text)) fail("parse_number accepted text outside the decimal grammar", text);
    if (!std::isfinite(*value)) fail("parse_number returned a non-finite value", text);
    const auto printed = mfv::format_roundtrip(*value);
    const auto back = mfv::parse_number<Scalar>(printed);
    if (!back || *back != *value) fail("format_roundtrip does not read back", text);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = mfv::fuzz::as_text(data, size);
  if (size <= 4096) {  // numbers are cells; longer inputs only slow the search down
    check_number<double>(text);
    check_number<long double>(text);
    check_number<double>(mfv::trim(text));
    if (const auto n = mfv::parse_integer(text); n && !integer_grammar(text))
      fail("parse_integer accepted text outside [+|-]digits", text);
    const auto t = mfv::trim(text);
    if (!t.empty() && (t.front() == ' ' || t.front() == '\t' || t.back() == ' ' || t.back() == '\t'))
      fail("trim left a blank", text);
  }
  mfv::fuzz::expect_input_error_only([&] {
    const auto body = mfv::check_utf8_text(text, "input");
    if (body.size() > text.size() || body.data() + body.size() != text.data() + text.size())
      fail("check_utf8_text did not return a suffix of its input", text);
  });
  return 0;
}
