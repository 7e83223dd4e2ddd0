// SPDX-License-Identifier: BSD-3-Clause
// `mpcal calibrate LOG --sensor imu`: the accelerometer by MPM and the gyroscope by
// the rotations between its static intervals, from one log of both sensors.

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <utility>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "estimators/base/number_format.h"
#include "estimators/base/units.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/calibration_study.h"
#include "experiments/commands/imu_calibration_study.h"
#include "experiments/commands/internal/noise_figures.h"
#include "experiments/output/build_info.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {
namespace {

void PrintGyroscopeSummary(const GyroCalibrationResult& g,
                           const std::optional<CalibrationPrediction>& prediction) {
  const std::optional<estimators::GyroParamVector> rms =
      prediction ? prediction->gyroscope_rms : std::nullopt;
  for (const std::string& note : g.notes) std::cerr << "mpcal: note: " << note << "\n";
  if (g.method == GyroMethod::kKnownAngle) {
    std::cout << "gyroscope calibrated by known angles from " << g.segments.size()
              << " turns and " << g.poses << " static intervals (in the fixture's "
              << "frame); sigma0 "
              << ReadableNumber(std::sqrt(g.estimate.variance_factor)) << "\n";
    for (const KnownAngleSegment& t : g.segments) {
      std::cout << "  " << t.name << ": " << ReadableNumber(t.start_s) << " to "
                << ReadableNumber(t.end_s) << " s about "
                << "xyz"[t.axis] << " by " << ReadableNumber(RadToDeg(t.angle_rad))
                << " deg\n";
    }
  } else {
    std::cout << "gyroscope calibrated by integration over " << g.poses
              << " static intervals; sigma0 "
              << ReadableNumber(std::sqrt(g.estimate.variance_factor)) << "\n"
              << "  time offset: " << g.time_offset.from << "\n";
    if (g.latitude_rad) {
      std::cout << "  Earth's rate at latitude "
                << ReadableNumber(RadToDeg(*g.latitude_rad))
                << " deg modelled; north's heading fitted in "
                << g.estimate.heading_rad.size() << " chain(s) of poses\n";
    }
  }
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    const bool bias = j >= estimators::kBiasX && j <= estimators::kBiasZ;
    const double f = j <= estimators::kSfZ ? 1.0
                     : bias                ? BiasUnitPerSi(LogSensor::kGyroscope)
                                           : kDegPerRad;
    const double sigma = std::sqrt(g.covariance(j, j)) * f;
    std::cout << "  " << estimators::GyroParamName(j) << " = "
              << ReadableNumber(g.estimate.xi[j] * f, sigma) << " +- "
              << ReadableNumber(sigma, sigma)
              << (bias ? " " + std::string(BiasUnitName(LogSensor::kGyroscope))
                       : std::string(j > estimators::kBiasZ ? " deg" : ""));
    if (rms)
      std::cout << " (predicted RMS " << ReadableNumber((*rms)[j] * f, sigma) << ")";
    std::cout << "\n";
  }
}

// The study can simulate both: the gyroscope by integration after an MPM
// accelerometer (the known-angle method's turns have no study yet: its design.yaml
// is the accelerometer's alone).
bool PredictsBoth(const ImuCalibrationResult& result) {
  return result.gyroscope.method == GyroMethod::kIntegration &&
         result.accelerometer.setup.method == estimators::Method::kNorm;
}

// motion.csv (the log's motion as the calibration sees it) into dir, and the study
// of both sensors on it.
StudyConfig ImuStudy(const std::filesystem::path& dir, const LogInput& input,
                     const ImuCalibrationResult& result, const CalibrateArgs& args) {
  const RecordedLog& log = input.log;
  const std::string made_by = "made by: " + args.command_line;
  sim::RecordedMotion motion = CalibrationMotion(
      log.t, ReadingsToSi(log.series[0], result.accelerometer.setup.scale),
      ReadingsToSi(log.series[1], result.gyroscope.scale), result, "motion.csv");
  const std::string text = sim::RecordedMotionCsv(
      motion.t, motion.specific_force_mps2, motion.rate_radps,
      made_by +
          "\nthe log's motion as the calibration sees it (design.yaml's log.motion): "
          "its calibrated readings\nin the accelerometer's frame, each rest exactly "
          "(zero rate, gravity along the direction\nthe calibrated rates carry the "
          "first rest's to)");
  motion.sha256 = Sha256Hex(text);
  WriteFileAtomically(dir / "motion.csv", text);
  return CalibrationImuStudy(
      result, MedianSampleRate(log.t), "positions.csv",
      std::make_shared<const sim::RecordedMotion>(std::move(motion)),
      PredictionTrials(args, true), made_by);
}

}  // namespace

int CalibrateImuCommand(const CalibrateArgs& args, const CalibrationRequest& request,
                        const LogInput& input, OutputFolder& folder) {
  folder.Claim(std::vector<std::string>{"rests.csv", "motions.csv", "motion.csv"});
  const RecordedLog& log = input.log;
  const std::string& accel_columns = input.specs[0];
  const std::string& gyro_columns = input.specs[1];
  std::optional<Activity> activity;
  activity.emplace("calibrating the log '" + args.log + "' (" +
                   std::to_string(log.t.size()) + " rows)");
  ImuCalibrationResult result =
      CalibrateImuLog(log.t, log.series[0], log.series[1], request, args.log);
  std::vector<std::string>& notes = result.accelerometer.notes;
  notes.insert(notes.end(), input.notes.begin(), input.notes.end());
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
  WriteCalibrationFiles(
      dir, ImuCalibrationJson(result, provenance, gyro_columns, input.gyro_file));
  WriteFileAtomically(dir / "rests.csv", GyroRestsCsv(result.gyroscope.rests));
  WriteFileAtomically(dir / "motions.csv", GyroMotionsCsv(result.gyroscope.motions));
  CalibrationNoise noise = MeasuredNoise(accel, log.t);
  noise.gyroscope_sigma = result.gyroscope.sigma;
  WriteFileAtomically(dir / "imu.yaml",
                      CalibrationImuYaml(noise, "made by: " + args.command_line));
  const std::optional<CalibrationPrediction> prediction =
      WriteCalibrationStudy(dir, log.t, log.series[0], accel,
                            PredictsBoth(result) ? ImuStudy(dir, input, result, args)
                                                 : OneSensorStudy(log.t, accel, args),
                            args, activity);
  WriteFileAtomically(
      dir / "report.md",
      CalibrationReport(accel, provenance, prediction, AlternativeProcedures(accel)) +
          GyroscopeReportSection(result.gyroscope, prediction));
  folder.Commit();
  PrintCalibrationSummary(accel);
  PrintGyroscopeSummary(result.gyroscope, prediction);
  std::cout << "wrote " << (dir / "calibration.json").string() << ", "
            << (dir / "report.md").string()
            << ", calibration.imucal.json, rests.csv, motions.csv, imu.yaml, "
            << (PredictsBoth(result) ? "motion.csv, " : "") << "design.yaml\n";
  return CalibrationEnd(dir, prediction);
}

}  // namespace mpcal::experiments
