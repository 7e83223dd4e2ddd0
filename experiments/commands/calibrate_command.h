#pragma once
// `mpcal calibrate LOG`: a recorded log in, a calibration out (calibration.json,
// intervals.csv, norm.csv, report.md) with the study that predicts how good this
// very calibration is (design.yaml, positions.csv, prediction/).

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/commands/cli.h"

namespace mpcal::experiments {

struct CalibrateArgs {
  std::string log;
  std::string sensor;  // accelerometer | gyroscope
  std::string method;  // default: mpm (accelerometer), mmpm (gyroscope)
  std::string out;     // default: results/calibration_<log stem>
  std::string units;
  std::vector<double> nominal_scale;  // 1 or 3 values, counts only
  std::string nominal_unit;
  std::string columns;  // default: the first four columns
  std::optional<double> gravity_mps2;
  std::optional<double> turntable_rate_dps;
  double init_static_s = 30.0;
  double min_interval_s = 1.0;
  double window_s = 1.0;
  std::optional<double> threshold;  // a fixed multiplier instead of the search
  std::string intervals_csv;
  std::string positions_csv;
  bool reject_outliers = false;
  std::string weighting = "diagonal";  // diagonal | full (the norm methods)
  int trials = 2000;                   // of the prediction; 0: none
  int threads = 1;
  std::string command_line;
};

CLI::App* AddCalibrateCommand(CLI::App& app, CalibrateArgs& args);
// Returns the exit status; throws ConfigError for bad flags or an unreadable log
// (exit 2) and CalibrationError when the log cannot be calibrated (exit 1), having
// written nothing.
int CalibrateCommand(const CalibrateArgs& args);

}  // namespace mpcal::experiments
