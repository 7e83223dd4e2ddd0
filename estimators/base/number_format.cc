// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/number_format.h"

#include <cmath>
#include <cstdio>

namespace mpcal {

std::string FormatNumber(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", *value);
  return buffer;
}

std::string ThreeDigits(const std::optional<double>& value) {
  if (!value) return "–";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", *value);
  return buffer;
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
