#pragma once
// `mpcal calibrate LOG`: a recorded log in, a calibration out (calibration.json,
// intervals.csv, norm.csv, report.md) with the study that predicts how good this
// very calibration is (design.yaml, positions.csv, prediction/).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/commands/cli.h"
#include "experiments/config/activity.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

struct CalibrateArgs {
  std::string log;
  std::string sensor;  // accelerometer | gyroscope | imu
  std::string method;  // default: mpm (accelerometer), mmpm (gyroscope)
  std::string out;     // required: no default folder inside the current one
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
  // --sensor imu: the gyroscope's units and nominal scale, and its bias's source.
  std::string gyro_units;
  std::vector<double> gyro_nominal_scale;
  std::string gyro_nominal_unit;
  std::string gyro_bias = "first";  // first | joint
  int threads = 1;
  std::string command_line;
};

CLI::App* AddCalibrateCommand(CLI::App& app, CalibrateArgs& args);
// Returns the exit status; throws ConfigError for bad flags or an unreadable log
// (exit 2) and CalibrationError when the log cannot be calibrated (exit 1), having
// written nothing.
int CalibrateCommand(const CalibrateArgs& args);

// The pieces the IMU's calibration (calibrate_imu_command.cc) shares with one
// sensor's: the request of args.sensor's columns of `log` (series 0), the output
// folder, the log's median sample rate [Hz].
CalibrationRequest MakeCalibrationRequest(const CalibrateArgs& args,
                                          const RecordedLog& log);
std::filesystem::path CalibrationOutDir(const CalibrateArgs& args);
double MedianSampleRate(const std::vector<double>& t);
// One value for every axis, or three; ConfigError naming `flag` otherwise.
std::optional<Eigen::Vector3d> NominalScaleOf(const std::vector<double>& values,
                                              const std::string& flag);
// intervals.csv, norm.csv, positions.csv and design.yaml of one sensor's calibration
// into dir, and (args.trials > 0) the Monte Carlo of that design.
std::optional<CalibrationPrediction> WriteCalibrationStudy(
    const std::filesystem::path& dir, const std::vector<double>& t,
    std::span<const Eigen::Vector3d> readings, const CalibrationResult& result,
    const CalibrationRequest& request, const CalibrateArgs& args,
    std::optional<Activity>& activity);
// The parameters with their reported standard deviations, in the log's units.
void PrintCalibrationSummary(const CalibrationResult& result,
                             const CalibrationRequest& request);
// `calibrate --sensor imu`.
int CalibrateImuCommand(const CalibrateArgs& args);

}  // namespace mpcal::experiments
