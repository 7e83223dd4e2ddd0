// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/apply_command.h"

#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "experiments/calibration/apply_calibration.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/commands/internal/log_input.h"
#include "experiments/logs/log_text.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/output/output_folder.h"

namespace mpcal::experiments {

CLI::App* AddApplyCommand(CLI::App& app, ApplyArgs& args) {
  CLI::App* c = app.add_subcommand(
      "apply",
      "correct a recorded log with a calibration.json (x = matrix (l - offset)): the "
      "same rows, timestamps and other columns, the sensor's three columns in SI");
  c->add_option("CALIBRATION", args.calibration,
                "calibration.json of mpcal calibrate, or imucal's calibration file "
                "(calibration.imucal.json: the accelerometer on columns 0,1,2,3, the "
                "gyroscope on 0,4,5,6)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("LOG", args.log, "the log to correct")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--out", args.out, "the corrected log to write")
      ->required()
      ->check(NonEmpty());
  c->add_option("--columns", args.columns,
                "the sensor's columns in this log (default: those of the calibration)");
  WithChoices(
      c->add_option("--sensor", args.sensor,
                    "correct only this sensor of an IMU calibration (default: "
                    "every sensor it holds), e.g. each file of one made from "
                    "two (--gyro-log), with --columns for this log's"),
      NamedChoices({LogSensor::kAccelerometer, LogSensor::kGyroscope}, LogSensorName));
  AddTimeUnitOption(*c, args.time_unit);
  AddSampleRateOption(*c, args.sample_rate_hz);
  return c;
}

std::vector<AppliedCalibration> OfSensor(std::vector<AppliedCalibration> calibrations,
                                         std::optional<LogSensor> sensor,
                                         const std::string& source) {
  if (!sensor) return calibrations;
  std::string held;
  std::vector<AppliedCalibration> kept;
  for (AppliedCalibration& c : calibrations) {
    held += (held.empty() ? "" : " and ") + std::string(LogSensorName(c.sensor));
    if (c.sensor == *sensor) kept.push_back(std::move(c));
  }
  if (kept.empty()) {
    throw ConfigError("--sensor " + std::string(LogSensorName(*sensor)) + ": '" + source +
                      "' calibrates the " + held + " only");
  }
  return kept;
}

int ApplyCommand(const ApplyArgs& args) {
  const std::filesystem::path inputs[] = {args.calibration, args.log};
  RefuseInputAsOutput(args.out, inputs);
  std::optional<Activity> activity;
  activity.emplace("reading the calibration file '" + args.calibration + "'");
  const std::vector<AppliedCalibration> calibrations =
      OfSensor(ReadCalibrationFile(args.calibration), args.sensor, args.calibration);
  activity.emplace("applying the calibration to the log '" + args.log + "'");
  const std::string text = ReadLogText(args.log);
  WriteFileAtomically(
      args.out,
      ApplyCalibration(calibrations, text, args.log, args.columns,
                       "made by: " + args.command_line,
                       {.unit = args.time_unit, .sample_rate_hz = args.sample_rate_hz}));
  std::cout << "wrote " << args.out << "\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
