// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal allan`: the overlapping Allan deviation, with confidence intervals, of a
// stream generated from a study's noise model (raw mode, one axis at a time) or of
// a recorded log (read as calibrate reads one: a time and three axes). Writes
// allan.csv, the fitted noise figures noise.csv and imu.yaml (logs/allan_fit.h,
// commands/internal/noise_figures.h), and returns the printable summary (the minimum
// of each axis: the averaging time beyond which drift outweighs the averaged white
// noise; N and K).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/calibration/log_units.h"
#include "experiments/commands/cli.h"
#include "experiments/config/study_config.h"
#include "experiments/logs/time_unit.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

struct AllanArgs {
  std::filesystem::path recorded_csv;    // empty: generate from the study's sensor
  std::string columns;                   // of recorded_csv (default: by unit, or 0,1,2,3)
  std::optional<TimeUnit> time_unit;     // of recorded_csv (default: header, detected)
  std::optional<double> sample_rate_hz;  // of recorded_csv without times
  std::optional<LogUnit> units;          // of recorded_csv (default: the header's)
  sim::SensorKind sensor = sim::SensorKind::kAccelerometer;
  std::int64_t samples = 1 << 20;
  std::uint64_t seed = 1;
  std::filesystem::path out_dir;
};

// config is needed to generate (absent with recorded_csv). Throws ConfigError for
// bad arguments or an unreadable log.
std::string RunAllan(const std::optional<StudyConfig>& config, const AllanArgs& args);

// The command line of `mpcal allan`: an optional study file and its --set values, the
// output folder (required: no default folder inside the current one).
struct AllanCommandArgs {
  AllanArgs allan;
  std::string config;
  std::vector<std::string> overrides;
  std::string out;
};
CLI::App* AddAllanCommand(CLI::App& app, AllanCommandArgs& args);
int AllanCommand(AllanCommandArgs args);

}  // namespace mpcal::experiments
