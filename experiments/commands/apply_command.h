// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal apply CALIBRATION LOG --out FILE`: the log corrected by calibration.json,
// same rows, timestamps and other columns (calibration/apply_calibration.h).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/log_units.h"
#include "experiments/commands/cli.h"
#include "experiments/logs/time_unit.h"

namespace mpcal::experiments {

struct ApplyArgs {
  std::string calibration;
  std::string log;
  std::string out;
  std::string columns;  // default: the calibration's
  std::string command_line;
  std::optional<TimeUnit> time_unit;     // default: the header's, else detected
  std::optional<double> sample_rate_hz;  // a log without times
  // One sensor of an IMU calibration, on this log (with --columns: on those).
  std::optional<LogSensor> sensor;
};

// The calibrations of `sensor` (all when not given). Throws ConfigError naming
// `source` and the sensors it holds when it has none of that sensor.
std::vector<AppliedCalibration> OfSensor(std::vector<AppliedCalibration> calibrations,
                                         std::optional<LogSensor> sensor,
                                         const std::string& source);

CLI::App* AddApplyCommand(CLI::App& app, ApplyArgs& args);
int ApplyCommand(const ApplyArgs& args);

}  // namespace mpcal::experiments
