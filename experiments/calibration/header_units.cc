// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/header_units.h"

#include <algorithm>
#include <array>
#include <vector>

#include "estimators/base/config_error.h"

namespace mpcal::experiments {
namespace {

struct UnitSpelling {
  std::string_view text;
  LogUnit unit;
};
constexpr std::array<UnitSpelling, 17> kSpellings = {{
    {"m s^-2", LogUnit::kMps2},
    {"m/s^2", LogUnit::kMps2},
    {"m/s2", LogUnit::kMps2},
    {"mps2", LogUnit::kMps2},
    {"g", LogUnit::kG},
    {"mg", LogUnit::kMg},
    {"rad s^-1", LogUnit::kRps},
    {"rad/s", LogUnit::kRps},
    {"rps", LogUnit::kRps},
    {"deg s^-1", LogUnit::kDps},
    {"deg/s", LogUnit::kDps},
    {"dps", LogUnit::kDps},
    {"counts", LogUnit::kCounts},
    {"count", LogUnit::kCounts},
    {"LSB", LogUnit::kCounts},
    {"lsb", LogUnit::kCounts},
    {"m s-2", LogUnit::kMps2},
}};

bool OfSensor(LogUnit unit, LogSensor sensor) {
  if (sensor == LogSensor::kAccelerometer) {
    return unit == LogUnit::kMps2 || unit == LogUnit::kG || unit == LogUnit::kMg;
  }
  return unit == LogUnit::kRps || unit == LogUnit::kDps;
}

std::string ColumnText(const AxisUnits& axes, std::size_t a) {
  return "column " + std::to_string(axes.columns[a]) + " (" + axes.names[a] + " [" +
         axes.units[a] + "])";
}

}  // namespace

std::optional<LogUnit> LogUnitNamed(std::string_view text) {
  for (const UnitSpelling& s : kSpellings) {
    if (s.text == text) return s.unit;
  }
  return std::nullopt;
}

std::optional<std::string> ColumnsByUnit(const LogHeader& header, LogSensor sensor) {
  std::size_t time = 0;
  while (time < header.units.size() && !TimeUnitNamed(header.units[time])) ++time;
  if (time == header.units.size()) time = 0;
  std::vector<std::size_t> axes;
  for (std::size_t k = 0; k < header.units.size(); ++k) {
    const std::optional<LogUnit> unit = LogUnitNamed(header.units[k]);
    if (k != time && unit && OfSensor(*unit, sensor)) axes.push_back(k);
  }
  if (axes.size() != 3) return std::nullopt;
  return std::to_string(time) + "," + std::to_string(axes[0]) + "," +
         std::to_string(axes[1]) + "," + std::to_string(axes[2]);
}

AxisUnits AxisUnitsOf(const RecordedLog& log, std::size_t series) {
  AxisUnits axes;
  axes.path = log.path;
  axes.columns = log.columns.at(series).axes;
  for (std::size_t a = 0; a < 3; ++a) {
    const auto c = static_cast<std::size_t>(axes.columns[a]);
    if (c < log.header.size()) axes.names[a] = log.header[c];
    if (c < log.units.size()) axes.units[a] = log.units[c];
  }
  return axes;
}

std::optional<LogUnit> DeclaredUnit(const AxisUnits& axes, LogSensor sensor,
                                    std::string_view flag) {
  const auto none = [](const std::string& unit) { return unit.empty(); };
  if (std::all_of(axes.units.begin(), axes.units.end(), none)) return std::nullopt;
  const auto fail = [&](std::size_t a, const std::string& why) {
    throw ConfigError(axes.path + ": the header's " + ColumnText(axes, a) + ": " + why +
                      "; give the " + std::string(LogSensorName(sensor)) +
                      "'s units with " + std::string(flag));
  };
  const std::optional<LogUnit> first = LogUnitNamed(axes.units[0]);
  for (std::size_t a = 0; a < 3; ++a) {
    const std::optional<LogUnit> unit = LogUnitNamed(axes.units[a]);
    if (axes.units[a].empty()) fail(a, "no unit, where the other axes have one");
    if (!unit) {
      fail(a,
           "a unit mpcal does not know (m s^-2, m/s^2, g, mg, rad s^-1, rad/s, "
           "deg s^-1, deg/s, counts)");
    }
    if (*unit != LogUnit::kCounts && !OfSensor(*unit, sensor)) {
      fail(a, "not a unit of the " + std::string(LogSensorName(sensor)) +
                  " (are these the other sensor's columns?)");
    }
    if (unit != first) fail(a, "another unit than " + ColumnText(axes, 0));
  }
  return first;
}

}  // namespace mpcal::experiments
