// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/number_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "estimators/base/number_text.h"

namespace mpcal {

std::string FormatNumber(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return "";
  // to_chars in general format with a precision is printf's %.9g in the "C" locale
  // ([charconv.to.chars]), byte for byte, without the locale and the format parse.
  char buffer[32];
  const std::to_chars_result end = std::to_chars(buffer, buffer + sizeof buffer, *value,
                                                 std::chars_format::general, 9);
  return std::string(buffer, end.ptr);
}

std::string ThreeDigits(const std::optional<double>& value) {
  if (!value) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", *value);
  return buffer;
}

namespace {

// `value` in fixed notation with `decimals` decimals; "-0.00" reads "0.00".
std::string Fixed(double value, int decimals) {
  char buffer[352];  // the widest double in %f with up to 15 decimals
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  std::string text = buffer;
  if (text.starts_with('-') && text.find_first_not_of("-0.") == std::string::npos) {
    text.erase(0, 1);
  }
  return text;
}

// The decimal exponent of |value|'s leading digit: 2 for 123.4, -3 for 0.00471.
int LeadingExponent(double value) {
  return static_cast<int>(std::floor(std::log10(std::abs(value))));
}

}  // namespace

std::string ReadableNumber(double value) {
  if (!std::isfinite(value)) return NumberText(value);
  const double rounded = RoundedToSignificant(value, 4);
  if (rounded == 0.0) return "0";
  if (std::abs(rounded) < 1e-4 || std::abs(value) >= 1e6) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", rounded);
    return buffer;
  }
  // The decimals of four digits after the leading one of the rounded value (9.9996
  // is "10"), none from 1000 on: the value itself to its integer (32768.4 is 32768).
  std::string text = Fixed(value, std::max(0, 3 - LeadingExponent(rounded)));
  if (text.find('.') != std::string::npos) {
    text.erase(text.find_last_not_of('0') + 1);
    if (text.ends_with('.')) text.pop_back();
  }
  return text;
}

std::string ReadableNumber(double value, double sigma) {
  if (!std::isfinite(value) || !std::isfinite(sigma) || sigma <= 0.0) {
    return ReadableNumber(value);
  }
  const int place = LeadingExponent(sigma) - 1;  // the second significant digit
  if (place >= 0) {
    const double step = std::pow(10.0, place);
    return Fixed(std::round(value / step) * step, 0);
  }
  return Fixed(value, std::min(-place, 15));
}

double RoundedToSignificant(double value, int digits) {
  if (!std::isfinite(value) || value == 0.0) return value;
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*e", std::clamp(digits, 1, 17) - 1, value);
  return std::strtod(buffer, nullptr);
}

double DecimalResolution(std::span<const double> values, int max_decimals) {
  for (int d = 0; d < max_decimals; ++d) {
    const double scale = std::pow(10.0, d);
    const bool all = std::all_of(values.begin(), values.end(), [&](double v) {
      const double scaled = v * scale;
      return std::abs(scaled - std::round(scaled)) <= 1e-3;
    });
    if (all) return 1.0 / scale;
  }
  return std::pow(10.0, -max_decimals);
}

void WriteCsvHeader(std::ostream& out, std::span<const std::string_view> columns) {
  for (std::size_t k = 0; k < columns.size(); ++k) out << (k ? "," : "") << columns[k];
  out << '\n';
}

std::string CsvText(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

}  // namespace mpcal
