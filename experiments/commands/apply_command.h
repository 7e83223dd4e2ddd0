// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal apply CALIBRATION LOG --out FILE`: the log corrected by calibration.json,
// same rows, timestamps and other columns (calibration/apply_calibration.h).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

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
};

CLI::App* AddApplyCommand(CLI::App& app, ApplyArgs& args);
int ApplyCommand(const ApplyArgs& args);

}  // namespace mpcal::experiments
