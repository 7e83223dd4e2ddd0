// `mpcal calibrate LOG --sensor imu`: the accelerometer by MPM and the gyroscope by
// the rotations between its static intervals, from one log of both sensors.

#include <iostream>
#include <optional>
#include <sstream>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/calibration_study.h"
#include "experiments/output/build_info.h"

namespace mpcal::experiments {
namespace {

constexpr char kImuColumns[] = "0,1,2,3,4,5,6";

// "t,ax,ay,az,gx,gy,gz" -> the accelerometer's "t,ax,ay,az" and the gyroscope's
// "t,gx,gy,gz".
std::pair<std::string, std::string> SplitImuColumns(const std::string& spec) {
  std::vector<std::string> entries;
  std::stringstream in(spec);
  for (std::string entry; std::getline(in, entry, ',');) entries.push_back(entry);
  if (entries.size() != 7 || spec.back() == ',') {
    throw ConfigError("--columns '" + spec +
                      "': --sensor imu takes the time and six axes, accelerometer "
                      "first (t,ax,ay,az,gx,gy,gz)");
  }
  return {entries[0] + "," + entries[1] + "," + entries[2] + "," + entries[3],
          entries[0] + "," + entries[4] + "," + entries[5] + "," + entries[6]};
}

void RefuseOneSensorFlags(const CalibrateArgs& a) {
  if (!a.method.empty() && a.method != "mpm") {
    throw ConfigError(
        "--sensor imu calibrates the accelerometer by mpm and the "
        "gyroscope by integration: --method " +
        a.method + " is not one");
  }
  if (a.turntable_rate_dps) {
    throw ConfigError(
        "--sensor imu needs no turntable: --turntable-rate-dps is for "
        "--sensor gyroscope (mmpm)");
  }
  if (!a.positions_csv.empty()) throw ConfigError("--positions is for mspm and spm");
  if (a.weighting != "diagonal") {
    throw ConfigError(
        "--sensor imu with --weighting full: the gyroscope's weight takes "
        "the accelerometer's diagonal mpm fit; give --sensor accelerometer");
  }
}

LogScale GyroscopeScale(const CalibrateArgs& a) {
  std::string units = a.gyro_units;
  if (units.empty() && a.units == "counts") units = "counts";
  if (units.empty()) {
    throw ConfigError("--sensor imu with --units " + a.units +
                      " needs --gyro-units (dps or rps) for the gyroscope's columns");
  }
  if (units != "counts" && !a.gyro_nominal_scale.empty()) {
    throw ConfigError("--gyro-nominal-scale is for a gyroscope in counts");
  }
  if (units == "counts" && a.gyro_nominal_scale.empty()) {
    throw ConfigError(
        "a gyroscope in counts needs --gyro-nominal-scale (counts per "
        "--gyro-nominal-unit, default dps)");
  }
  std::optional<LogUnit> nominal_unit;
  if (!a.gyro_nominal_unit.empty()) nominal_unit = ParseLogUnit(a.gyro_nominal_unit);
  if (units == "counts" && !nominal_unit) nominal_unit = LogUnit::kDps;
  return MakeLogScale(LogSensor::kGyroscope, *ParseLogUnit(units),
                      NominalScaleOf(a.gyro_nominal_scale, "--gyro-nominal-scale"),
                      nominal_unit);
}

void PrintGyroscopeSummary(const GyroCalibrationResult& g, const LogScale& scale) {
  std::cout << "gyroscope calibrated by integration over " << g.poses
            << " static intervals; sigma0 "
            << FormatNumber(std::sqrt(g.estimate.variance_factor)) << "\n";
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    const double f = j <= estimators::kSfZ     ? 1.0
                     : j <= estimators::kBiasZ ? 1.0 / scale.gain[j - estimators::kBiasX]
                                               : kDegPerRad;
    std::cout << "  " << estimators::GyroParamName(j) << " = "
              << FormatNumber(g.estimate.xi[j] * f) << " +- "
              << FormatNumber(std::sqrt(g.covariance(j, j)) * f) << "\n";
  }
}

}  // namespace

int CalibrateImuCommand(const CalibrateArgs& args) {
  RefuseOneSensorFlags(args);
  const std::string columns = args.columns.empty() ? kImuColumns : args.columns;
  const auto [accel_columns, gyro_columns] = SplitImuColumns(columns);
  std::optional<Activity> activity;
  activity.emplace("reading the log '" + args.log + "' (--columns " + columns + ")");
  const RecordedLog log = ReadRecordedLog(args.log, {accel_columns, gyro_columns});
  activity.emplace("calibrating the log '" + args.log + "' (" +
                   std::to_string(log.t.size()) + " rows)");
  CalibrateArgs accel_args = args;
  accel_args.sensor = "accelerometer";
  ImuCalibrationRequest request;
  request.accelerometer = MakeCalibrationRequest(accel_args, log);
  request.gyroscope_scale = GyroscopeScale(args);
  request.bias_poses = args.gyro_bias == "joint" ? estimators::GyroBiasPoses::kAll
                                                 : estimators::GyroBiasPoses::kFirst;
  const ImuCalibrationResult result =
      CalibrateImuLog(log.t, log.series[0], log.series[1], request, args.log);
  const std::filesystem::path dir = CalibrationOutDir(args);
  activity.emplace("writing the calibration to '" + dir.string() + "'");
  const CalibrationProvenance provenance{log.path,
                                         log.bytes,
                                         log.sha256,
                                         accel_columns,
                                         !args.gravity_mps2.has_value(),
                                         args.command_line,
                                         std::string(Version()),
                                         std::string(GitRevision())};
  EnsureDirectory(dir);
  const CalibrationResult& accel = result.accelerometer;
  const CalibrationRequest& accel_request = request.accelerometer;
  WriteFileAtomically(dir / "calibration.json",
                      ImuCalibrationJson(result, request, provenance, gyro_columns));
  const std::optional<CalibrationPrediction> prediction = WriteCalibrationStudy(
      dir, log.t, log.series[0], accel, accel_request, args, activity);
  WriteFileAtomically(
      dir / "report.md",
      CalibrationReport(accel, accel_request, provenance, prediction,
                        AlternativeProcedures(accel, accel_request)) +
          GyroscopeReportSection(result.gyroscope, request.gyroscope_scale,
                                 request.bias_poses));
  PrintCalibrationSummary(accel, accel_request);
  PrintGyroscopeSummary(result.gyroscope, request.gyroscope_scale);
  std::cout << "wrote " << (dir / "calibration.json").string() << ", "
            << (dir / "report.md").string() << ", design.yaml\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
