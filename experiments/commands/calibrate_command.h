// SPDX-License-Identifier: BSD-3-Clause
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

#include "estimators/base/activity.h"
#include "estimators/base/config_error.h"
#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/commands/cli.h"
#include "experiments/commands/internal/log_input.h"
#include "experiments/commands/internal/noise_figures.h"
#include "experiments/config/study_config.h"
#include "experiments/logs/glitches.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/output/output_folder.h"

namespace mpcal::experiments {

struct CalibrateArgs {
  std::string log;
  // The flags that are fields of the request as given: --sensor, --method,
  // --nominal-unit, --gravity-mps2, the detector's, --threshold, --reject-outliers,
  // --weighting, --gyro-units, --gyro-nominal-unit, --gyro-bias.
  CalibrationRequest request;
  // The flags that become fields once read (by CalibrateCommand): 1 or 3 values,
  // deg/s, files, units the header may give.
  std::vector<double> nominal_scale;
  std::vector<double> gyro_nominal_scale;
  std::optional<double> turntable_rate_dps;
  std::optional<double> gyro_full_scale_dps;  // --gyro-full-scale-dps
  std::string gyro_time_offset;               // --gyro-time-offset, as typed
  std::optional<double> rotation_angle_deg;   // --rotation-angle-deg
  std::optional<double> latitude_deg;         // --latitude-deg
  std::string intervals_csv;
  std::string positions_csv;
  std::string out;      // required: no default folder inside the current one
  std::string columns;  // default: by the header's units, else the first four (imu: 7)
  std::optional<LogUnit> units;       // default: the header's (request.units once read)
  std::string gyro_log;               // imu: the gyroscope's own file
  std::string gyro_columns;           // its columns (default as for columns)
  std::optional<TimeUnit> time_unit;  // default: the header's, else detected
  std::optional<double> sample_rate_hz;  // a log without times
  std::optional<int> trials;             // of the prediction; 0: none; absent:
                                         // PredictionTrials
  int threads = 1;
  std::string command_line;
};

// The prediction's trials by default: one sensor's trials cost microseconds; an
// IMU's, with the gyroscope by integration, fit the whole log's motion each (about
// 20 ms at 50k rows), where 200 trials give each RMS to 5 % (1 / sqrt(2 M)).
inline constexpr int kPredictionTrials = 2000;
inline constexpr int kIntegrationPredictionTrials = 200;
// The trials of the prediction (--trials, else the default above; at least 1: a
// design.yaml's study runs at least one).
int PredictionTrials(const CalibrateArgs& args, bool integration);

CLI::App* AddCalibrateCommand(CLI::App& app, CalibrateArgs& args);
// Returns the exit status; throws ConfigError for bad flags or an unreadable log
// (exit 2) and CalibrationError when the log cannot be calibrated (exit 1), having
// written nothing. The request is validated before the log is read (with --units;
// without, once its header has given the units).
int CalibrateCommand(const CalibrateArgs& args);

// The pieces the IMU's calibration (calibrate_imu_command.cc) shares with one
// sensor's: the output folder, one sensor's study files, its summary.
std::filesystem::path CalibrationOutDir(const CalibrateArgs& args);
// The files the calibration reads (the log, --intervals, --positions), which no
// output may be, and those it writes into its folder (prediction/ is a run's folder
// of its own).
std::vector<std::filesystem::path> CalibrationInputs(const CalibrateArgs& args);
std::span<const std::string> CalibrationOutputNames();
// calibration.json (its text `calibration_json`) and the same calibration in
// imucal's form, calibration.imucal.json (calibration/imucal_file.h), into dir.
void WriteCalibrationFiles(const std::filesystem::path& dir,
                           const std::string& calibration_json);
// What the calibration measured of the sensor's noise (imu.yaml), at the log's mean
// rate over `t`.
CalibrationNoise MeasuredNoise(const CalibrationResult& result,
                               std::span<const double> t);

// The end of a calibration whose files are written: kExitOk, or after a stop request
// (SIGINT, SIGTERM) one line on stderr of what the folder holds and
// kExitInterrupted.
int CalibrationEnd(const std::filesystem::path& dir,
                   const std::optional<CalibrationPrediction>& prediction);
// The log's median sample rate [Hz], as its timestamps resolve it: the median period
// rounded to the timestamps' decimal step, its inverse to the digits that step
// carries (100 for "0.0000, 0.0100, ...").
double MedianSampleRate(const std::vector<double>& t);
// The study of one sensor's calibration (CalibrationStudy) over the log's times `t`.
StudyConfig OneSensorStudy(const std::vector<double>& t, const CalibrationResult& result,
                           const CalibrateArgs& args);
// intervals.csv, norm.csv of one sensor's calibration, positions.csv and design.yaml
// of its `study` (OneSensorStudy, or an IMU's) into dir, and (args.trials > 0, no
// stop requested) the Monte Carlo of that design into dir/prediction, which a stop
// request ends early. An earlier run's prediction/ is removed first (only the files
// its manifest names); with --trials 0 a note on stderr says so.
std::optional<CalibrationPrediction> WriteCalibrationStudy(
    const std::filesystem::path& dir, const std::vector<double>& t,
    std::span<const Eigen::Vector3d> readings, const CalibrationResult& result,
    const StudyConfig& study, const CalibrateArgs& args,
    std::optional<Activity>& activity);
// The log of the request's sensors (commands/internal/log_input.h), and the request
// with the units its header declares where no flag gives them (--units, and for an
// imu --gyro-units), validated. Throws ConfigError: the reader's, the units neither
// given nor declared, Validate's.
LogInput ReadCalibrationLog(const CalibrateArgs& args, CalibrationRequest& request);
// The parameters with their reported standard deviations, in the log's units (on
// stdout), after the notes of what the log contradicted (on stderr).
void PrintCalibrationSummary(const CalibrationResult& result);
// `calibrate --sensor imu`, for the validated request of args, into the folder
// (locked, its names claimed).
int CalibrateImuCommand(const CalibrateArgs& args, const CalibrationRequest& request,
                        const LogInput& input, OutputFolder& folder);

}  // namespace mpcal::experiments
