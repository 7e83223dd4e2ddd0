// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A log's header as a declaration of its units (EuRoC and Kalibr write
// "a_RS_S_x [m s^-2]", "w_RS_S_x [rad s^-1]"): the sensor units its brackets name,
// and the columns of each sensor found by them, so that such a log needs neither
// --units nor --columns.
//
//   m s^-2, m/s^2, m/s2, mps2        mps2      rad s^-1, rad/s, rps         rps
//   g                                g         deg s^-1, deg/s, dps         dps
//   mg                               mg        counts, count, LSB           counts

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "experiments/calibration/log_units.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

// The unit a header's brackets name (the table); none for any other text.
std::optional<LogUnit> LogUnitNamed(std::string_view text);

// The columns of `sensor` by the header's units, as a column spec "0,4,5,6": the time
// column (the first whose unit is one of time, else column 0) and the columns whose
// unit is a physical unit of the sensor, in order; none unless there are exactly
// three.
std::optional<std::string> ColumnsByUnit(const LogHeader& header, LogSensor sensor);

// What a log's header says of the three axes of one of its column specs.
struct AxisUnits {
  std::string path;  // the log's
  std::array<int, 3> columns{};
  std::array<std::string, 3> names, units;  // empty without a header or a unit
};
AxisUnits AxisUnitsOf(const RecordedLog& log, std::size_t series);

// The unit the header declares for the three axes: none when it declares none of
// them. Throws ConfigError naming `flag` (--units or --gyro-units) and the columns
// when it declares some and not others, different units, a unit not in the table, or
// one of the other sensor.
std::optional<LogUnit> DeclaredUnit(const AxisUnits& axes, LogSensor sensor,
                                    std::string_view flag);

}  // namespace mpcal::experiments
