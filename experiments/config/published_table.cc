// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/published_table.h"

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/text_file.h"
#include "experiments/config/parameter_labels.h"

namespace mpcal::experiments {
namespace {

constexpr std::string_view kHeader = "sensor,parameter,axis,relative_rms_pct";

[[noreturn]] void Fail(const std::string& source, int line, const std::string& what) {
  throw ConfigError(source + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

sim::SensorKind ParseSensor(const std::string& source, int line, const std::string& s) {
  if (const auto kind = ParseSensorName(s)) return *kind;
  Fail(source, line, "sensor '" + s + "' must be accelerometer or gyroscope");
}

int ParseParameter(const std::string& source, int line, sim::SensorKind sensor,
                   const std::string& parameter, const std::string& axis) {
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const ParameterLabel l = LabelOf(sensor, j);
    if (l.parameter == parameter && l.axis == axis) return j;
  }
  Fail(source, line,
       "no parameter '" + parameter + "' with axis '" + axis +
           "' (scale_factor|bias: x,y,z; nonorthogonality: yz,zy,zx)");
}

// A decimal number (fixed or scientific; no hex, inf or nan) > 0 and within the
// normal range of a double.
double ParseValue(const std::string& source, int line, const std::string& text) {
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v,
                                            std::chars_format::general);
  if (error == std::errc::result_out_of_range) {
    Fail(source, line, "relative_rms_pct '" + text + "' is out of the range of a double");
  }
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(v) ||
      v <= 0.0) {
    Fail(source, line,
         "relative_rms_pct '" + text + "' must be a decimal number > 0 (e.g. 8.1)");
  }
  return v;
}

// One line without its end: a trailing '\r' (a file saved with CRLF ends) goes.
bool ReadLine(std::istream& in, std::string& text) {
  if (!std::getline(in, text)) return false;
  if (!text.empty() && text.back() == '\r') text.pop_back();
  return true;
}

}  // namespace

std::vector<PublishedCell> ReadPublishedTable(std::istream& in,
                                              const std::string& source) {
  std::string text;
  int line = 1;
  if (!ReadLine(in, text) || text != kHeader) {
    Fail(source, 1, "the header must be '" + std::string(kHeader) + "'");
  }
  std::vector<PublishedCell> cells;
  std::set<std::pair<int, int>> seen;
  while (ReadLine(in, text)) {
    ++line;
    if (text.empty()) continue;
    const std::vector<std::string> f = SplitCsv(text);
    if (f.size() != 4)
      Fail(source, line, "expected 4 fields, got " + std::to_string(f.size()));
    PublishedCell c;
    c.sensor = ParseSensor(source, line, f[0]);
    c.parameter = ParseParameter(source, line, c.sensor, f[1], f[2]);
    c.relative_rms_pct = ParseValue(source, line, f[3]);
    c.line = line;
    if (!seen.insert({static_cast<int>(c.sensor), c.parameter}).second) {
      Fail(source, line, "the cell " + f[0] + " " + f[1] + " " + f[2] + " appears twice");
    }
    cells.push_back(c);
  }
  if (cells.empty()) Fail(source, line, "the table has no cells");
  return cells;
}

std::vector<PublishedCell> ReadPublishedTable(const std::filesystem::path& path) {
  // A published table is a few KB.
  constexpr TextLimits kLimits{.max_bytes = std::uintmax_t{1} << 24,
                               .max_lines = std::uintmax_t{1} << 20,
                               .max_line_bytes = std::size_t{1} << 16,
                               .lines_advice = {}};
  std::istringstream in(ReadTextFile(path, "table", kLimits));
  return ReadPublishedTable(in, path.string());
}

}  // namespace mpcal::experiments
