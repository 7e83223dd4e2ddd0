// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The log a command reads, as its flags say: LOG (and, for an IMU, --gyro-log), the
// columns of each sensor (--columns and --gyro-columns; else those the header's units
// name, calibration/header_units.h; else the first ones), the time unit
// (--time-unit, else the header's, else detected: logs/time_unit.h), or the rate of a
// log without times (--sample-rate-hz: logs/sample_index.h). One reader
// (logs/recorded_log.h) for calibrate, apply and allan.
//
// Two files are one log on the accelerometer's times: each file's glitches are
// dropped (logs/glitches.h), then the gyroscope's readings are interpolated onto the
// accelerometer's times (logs/log_alignment.h).

#include <CLI/CLI.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/header_units.h"
#include "experiments/calibration/log_units.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/logs/time_unit.h"

namespace mpcal::experiments {

struct LogInputFlags {
  std::string log;
  std::string columns;   // empty: by the header's units, else the first columns
  std::string gyro_log;  // empty: one file holds both sensors of an IMU
  std::string gyro_columns;
  std::optional<TimeUnit> time_unit;
  std::optional<double> sample_rate_hz;  // a log of sample indices, or no time column
};

struct LogInput {
  RecordedLog log;                 // one series per sensor, in the order asked
  std::vector<std::string> specs;  // the column spec of each series, as read
  std::vector<AxisUnits> axes;     // what its file's header says of each series
  // The gyroscope's own file (--gyro-log), as calibration.json names it.
  std::optional<CalibrationLogFile> gyro_file;
  // What the reader decided that no flag said (columns by the header's units, a time
  // unit detected or declared other than seconds) and the glitches dropped.
  std::vector<std::string> notes;
};

// Reads the log of `sensors` (one, or an IMU's accelerometer and gyroscope), dropping
// glitches when `drop_glitches`. Throws ConfigError: what the reader throws; --columns
// of an IMU in one file without 7 entries (with --gyro-log: 4); --gyro-log or
// --gyro-columns for one sensor.
LogInput ReadLogInput(const LogInputFlags& flags, std::span<const LogSensor> sensors,
                      bool drop_glitches);

// --time-unit s|ms|us|ns, the time column's unit, on `command`.
CLI::Option* AddTimeUnitOption(CLI::App& command, std::optional<TimeUnit>& time_unit);
// --sample-rate-hz R, the rate of a log without times, on `command`.
CLI::Option* AddSampleRateOption(CLI::App& command, std::optional<double>& rate_hz);

// The unit of series `s` of the input: `given`, else the header's
// (calibration/header_units.h); none when neither says.
std::optional<LogUnit> UnitOf(const LogInput& input, std::size_t s, LogSensor sensor,
                              std::optional<LogUnit> given, std::string_view flag);

}  // namespace mpcal::experiments
