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
#include "experiments/logs/glitches.h"
#include "experiments/output/build_info.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/point_runner.h"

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

void PrintGyroscopeSummary(const GyroCalibrationResult& g) {
  for (const std::string& note : g.notes) std::cerr << "mpcal: note: " << note << "\n";
  const LogScale& scale = g.scale;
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

int CalibrateImuCommand(const CalibrateArgs& args, const CalibrationRequest& request,
                        OutputFolder& folder) {
  folder.Claim(std::vector<std::string>{"rests.csv"});
  const std::string columns = args.columns.empty() ? kImuColumns : args.columns;
  const auto [accel_columns, gyro_columns] = SplitImuColumns(columns);
  std::optional<Activity> activity;
  activity.emplace("reading the log '" + args.log + "' (--columns " + columns + ")");
  RecordedLog log = ReadRecordedLog(args.log, {accel_columns, gyro_columns});
  const std::vector<Glitch> glitches = DropGlitches(log);
  activity.emplace("calibrating the log '" + args.log + "' (" +
                   std::to_string(log.t.size()) + " rows)");
  ImuCalibrationResult result =
      CalibrateImuLog(log.t, log.series[0], log.series[1], request, args.log);
  AddGlitchNotes(glitches, result.accelerometer);
  const std::filesystem::path& dir = folder.path();
  activity.emplace("writing the calibration to '" + dir.string() + "'");
  const CalibrationProvenance provenance{.log_path = log.path,
                                         .log_bytes = log.bytes,
                                         .log_sha256 = log.sha256,
                                         .columns = accel_columns,
                                         .command = args.command_line,
                                         .version = std::string(Version()),
                                         .revision = std::string(GitRevision())};
  const CalibrationResult& accel = result.accelerometer;
  WriteFileAtomically(dir / "calibration.json",
                      ImuCalibrationJson(result, provenance, gyro_columns));
  WriteFileAtomically(dir / "rests.csv", GyroRestsCsv(result.gyroscope.rests));
  const std::optional<CalibrationPrediction> prediction =
      WriteCalibrationStudy(dir, log.t, log.series[0], accel, args, activity);
  WriteFileAtomically(dir / "report.md", CalibrationReport(accel, provenance, prediction,
                                                           AlternativeProcedures(accel)) +
                                             GyroscopeReportSection(result.gyroscope));
  folder.Commit();
  PrintCalibrationSummary(accel);
  PrintGyroscopeSummary(result.gyroscope);
  std::cout << "wrote " << (dir / "calibration.json").string() << ", "
            << (dir / "report.md").string() << ", rests.csv, design.yaml\n";
  return CalibrationEnd(dir, prediction, args);
}

}  // namespace mpcal::experiments
