// SPDX-License-Identifier: BSD-3-Clause
// `mpcal calibrate` says what the log contradicted where a user reads it (stderr,
// calibration.json's log_notes, report.md), refuses an IMU's columns read twice, and
// names the flag of an empty nominal scale.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A simulated log's text at dir/imu.csv, with `edit` applied to its data rows.
fs::path WriteLog(const fs::path& dir, const StudyConfig& study,
                  const std::function<void(std::vector<std::string>&)>& edit) {
  const SimulatedLogFiles files =
      SimulateLog(study, "test.yaml", study.seed, "made by: a test");
  std::vector<std::string> lines = Lines(files.log);
  edit(lines);
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  fs::create_directories(dir);
  WriteFileAtomically(dir / "imu.csv", text);
  return dir / "imu.csv";
}

CalibrateArgs Args(const fs::path& log, const fs::path& out) {
  CalibrateArgs a;
  a.log = log.string();
  a.request.sensor = CalibrationSensor::kAccelerometer;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

// A 5 s rest under the default --init-static-s 30 and a 0 written into one row
// (line 1000): each is a note on stderr, in calibration.json's log_notes and in
// report.md; for one sensor and for an IMU's both.
TEST(CalibrateLogChecks, NotesReachStderrCalibrationJsonAndTheReport) {
  const TempDir dir = FreshTempDir("calibrate_log_notes");
  for (const std::string file : {"log_handheld.yaml", "log_imu.yaml"}) {
    SCOPED_TRACE(file);
    const StudyConfig study =
        ExampleStudy(file, {"log.initial_static_s=5", "samples_per_position=300"});
    const fs::path log = WriteLog(dir / file, study, [](std::vector<std::string>& l) {
      l[999] = l[999].substr(0, l[999].find(',')) + ",0" +
               l[999].substr(l[999].find(',', l[999].find(',') + 1));
    });
    CalibrateArgs args = Args(log, dir / file / "out");
    if (file == "log_imu.yaml") {
      args.request.sensor = CalibrationSensor::kImu;
      args.gyro_nominal_scale = {100.0};
    }
    ::testing::internal::CaptureStderr();
    ASSERT_EQ(CalibrateCommand(args), kExitOk);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("mpcal: note: --init-static-s 30 s: the log moves"),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("mpcal: note: line 1000 "), std::string::npos) << err;
    json cal = json::parse(ReadFile(dir / file / "out" / "calibration.json"));
    if (file == "log_imu.yaml") cal = cal.at("accelerometer");
    ASSERT_EQ(cal.at("log_notes").size(), 2u);
    const std::string report = ReadFile(dir / file / "out" / "report.md");
    EXPECT_NE(report.find("**What the log contradicted**"), std::string::npos);
    EXPECT_NE(report.find("- line 1000 (t = "), std::string::npos) << report;
  }
}

// The accelerometer's columns given as the gyroscope's too, whole or in part:
// refused before anything is fitted, naming the shared column, as apply refuses it.
TEST(CalibrateLogChecks, AnImusColumnsReadTwiceAreRefused) {
  const TempDir dir = FreshTempDir("calibrate_shared_columns");
  const fs::path log =
      WriteLog(dir, ExampleStudy("log_imu.yaml"), [](std::vector<std::string>&) {});
  for (const auto& [columns, shared] :
       {std::pair{"0,1,2,3,1,2,3", "share column 1 (ax)"},
        std::pair{"t,ax,ay,az,gx,gy,az", "share column 3 (az)"}}) {
    CalibrateArgs args = Args(log, dir / "out");
    args.request.sensor = CalibrationSensor::kImu;
    args.gyro_nominal_scale = {100.0};
    args.columns = columns;
    try {
      CalibrateCommand(args);
      ADD_FAILURE() << columns << " calibrated";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(shared), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// An empty --nominal-scale or --gyro-nominal-scale is the flag's error, not "0".
TEST(CalibrateLogChecks, AnEmptyNominalScaleNamesTheFlag) {
  const TempDir dir = FreshTempDir("calibrate_empty_scale");
  const fs::path log =
      WriteLog(dir, ExampleStudy("log_imu.yaml"), [](std::vector<std::string>&) {});
  for (const std::string flag : {"--nominal-scale", "--gyro-nominal-scale"}) {
    for (const std::string value : {"", "1,,2"}) {
      CalibrateArgs args;
      CLI::App app;
      AddCalibrateCommand(app, args);
      std::vector<std::string> argv = {"calibrate", log.string(), "--sensor", "imu",
                                       "--units",   "counts",     "--out",    "o",
                                       flag,        value};
      std::reverse(argv.begin(), argv.end());  // CLI11 takes the arguments reversed
      try {
        app.parse(argv);
        CalibrateCommand(args);
        ADD_FAILURE() << flag << " '" << value << "' accepted";
      } catch (const CLI::ParseError& e) {
        EXPECT_NE(std::string(e.what()).find("must not be empty"), std::string::npos)
            << e.what();
        EXPECT_EQ(value, "");
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(flag + " takes one value or three"),
                  std::string::npos)
            << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
