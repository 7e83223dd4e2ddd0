// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/decimal_number.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>

namespace mpcal {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Why `text` is not a plain decimal, in words; "" when it is one.
std::string NotDecimal(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string_view body = !lower.empty() && (lower[0] == '+' || lower[0] == '-')
                                    ? std::string_view(lower).substr(1)
                                    : std::string_view(lower);
  if (body == "inf" || body == ".inf" || body == "infinity" || body == "nan" ||
      body == ".nan") {
    return "must be finite";
  }
  if (body.starts_with("0x")) return "is hex: write the number in decimal";
  if (body.starts_with("0o")) return "is octal: write the number in decimal";
  if (body.starts_with("0b")) return "is binary: write the number in decimal";
  if (body.find('_') != std::string_view::npos) {
    return "has '_' separators: write the digits without them";
  }
  if (body.find(':') != std::string_view::npos) {
    return "is sexagesimal (a:b): write the number in decimal";
  }
  return "";
}

// The grammar of the header, checked before from_chars (which would also accept
// "inf", "nan" and, in general format, forms this rejects).
bool IsPlainDecimal(std::string_view t) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < t.size() && IsDigit(t[i])) ++i, ++digits;
  if (i < t.size() && t[i] == '.') {
    ++i;
    while (i < t.size() && IsDigit(t[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < t.size() && IsDigit(t[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == t.size();
}

}  // namespace

DecimalNumber ParseDecimal(std::string_view text) {
  // The common case first and cheaply (a log has hundreds of thousands of numbers);
  // the words for what is wrong only when something is.
  if (!IsPlainDecimal(text)) {
    const std::string why = NotDecimal(text);
    return {std::nullopt, why.empty() ? "is not a decimal number" : why};
  }
  // from_chars does not take a leading '+'.
  const std::string_view digits = text[0] == '+' ? text.substr(1) : text;
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(),
                                            value, std::chars_format::general);
  if (error == std::errc::result_out_of_range) {
    return {std::nullopt, "is out of the range of a double (about 1e-308 to 1e308)"};
  }
  if (error != std::errc() || end != digits.data() + digits.size() ||
      !std::isfinite(value)) {
    return {std::nullopt, "is not a decimal number"};
  }
  return {value, {}};
}

DecimalInteger ParseDecimalInteger(std::string_view text) {
  const DecimalNumber real = ParseDecimal(text);
  if (!real.value) return {std::nullopt, real.problem};
  const std::string_view digits = text[0] == '+' ? text.substr(1) : text;
  std::int64_t value = 0;
  const auto [end, error] =
      std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc() && end == digits.data() + digits.size()) return {value, ""};
  // A real: an exact integer within int64 (2^63 is the first double beyond it).
  const double v = *real.value;
  if (v != std::floor(v)) return {std::nullopt, "is not an integer"};
  if (!(std::abs(v) < 9223372036854775808.0)) {
    return {std::nullopt, "is out of the range of a 64-bit integer"};
  }
  return {static_cast<std::int64_t>(v), ""};
}

}  // namespace mpcal
