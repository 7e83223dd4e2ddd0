// SPDX-License-Identifier: BSD-3-Clause
// `mpcal calibrate --sensor imu` on the forms of a log labs and datasets record: a
// EuRoC/Kalibr file (ns since the epoch, gyroscope first, SI units named in its
// header comment) with no --units or --columns, and the accelerometer and gyroscope
// in separate files on their own times (--gyro-log), against the same recording as
// one log of counts.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/digest.h"
#include "estimators/base/units.h"
#include "experiments/commands/apply_command.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/logs/recorded_log.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kOffsetCounts = 32768;        // log_imu.yaml's ADC offset
constexpr double kAccelCountsPerMps2 = 300.0;  // and its scales
constexpr double kGyroCountsPerDps = 100.0;

// log_imu.yaml (raw counts, handheld poses, +-10 % jitter) at 200 Hz: its rows in
// even and odd halves make two 100 Hz logs on interleaved times.
RecordedLog SimulatedRecording() {
  const StudyConfig study = ExampleStudy(
      "log_imu.yaml",
      {"sample_rate_hz=200", "samples_per_position=600", "positions=fibonacci:24"});
  const SimulatedLogFiles files =
      SimulateLog(study, "test.yaml", study.seed, "made by: a test");
  return ParseRecordedLog(files.log, "imu.csv", {"0,1,2,3", "0,4,5,6"});
}

std::string Row(const std::string& t, const Eigen::Vector3d& a) {
  std::ostringstream row;
  row.precision(17);
  row << t << ',' << a[0] << ',' << a[1] << ',' << a[2];
  return row.str();
}

std::string Seconds(double t) {
  std::ostringstream s;
  s.precision(17);
  s << t;
  return s.str();
}

// Rows first, first + 2, ... of series `s` (or both, joined) as a log of counts.
std::string Rows(const RecordedLog& log, std::size_t first, int series) {
  std::string text;
  for (std::size_t k = first; k < log.t.size(); k += 2) {
    const std::string t = Seconds(log.t[k]);
    if (series < 0) {
      std::ostringstream gyro;
      gyro.precision(17);
      const Eigen::Vector3d& g = log.series[1][k];
      gyro << ',' << g[0] << ',' << g[1] << ',' << g[2];
      text += Row(t, log.series[0][k]) + gyro.str() + "\n";
    } else {
      text += Row(t, log.series[static_cast<std::size_t>(series)][k]) + "\n";
    }
  }
  return text;
}

// The even rows as EuRoC writes its imu0/data.csv: ns since the epoch, the gyroscope
// in rad/s first, the accelerometer in m/s^2, CRLF, the header a comment.
std::string EurocRows(const RecordedLog& log) {
  constexpr std::int64_t kEpochNs = 1403636579000000000;
  std::string text =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\r\n";
  for (std::size_t k = 0; k < log.t.size(); k += 2) {
    const auto ns = kEpochNs + static_cast<std::int64_t>(std::llround(log.t[k] * 1e9));
    const Eigen::Vector3d w =
        (log.series[1][k].array() - kOffsetCounts) / kGyroCountsPerDps * kRadPerDeg;
    const Eigen::Vector3d a =
        (log.series[0][k].array() - kOffsetCounts) / kAccelCountsPerMps2;
    std::ostringstream row;
    row.precision(17);
    row << ns << ',' << w[0] << ',' << w[1] << ',' << w[2] << ',' << a[0] << ',' << a[1]
        << ',' << a[2] << "\r\n";
    text += row.str();
  }
  return text;
}

CalibrateArgs ImuArgs(const fs::path& log, const fs::path& out) {
  CalibrateArgs a;
  a.log = log.string();
  a.request.sensor = CalibrationSensor::kImu;
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

CalibrateArgs CountsImuArgs(const fs::path& log, const fs::path& out) {
  CalibrateArgs a = ImuArgs(log, out);
  a.units = LogUnit::kCounts;
  a.nominal_scale = {kAccelCountsPerMps2};
  a.gyro_nominal_scale = {kGyroCountsPerDps};
  return a;
}

struct Calibrated {
  ReportedCalibration accelerometer;
  ReportedGyroCalibration gyroscope;
};

Calibrated Calibrate(const CalibrateArgs& args) {
  EXPECT_EQ(CalibrateCommand(args), kExitOk);
  const json c = json::parse(ReadFile(fs::path(args.out) / "calibration.json"));
  return {ReadReported(c.at("accelerometer")), ReadReportedGyroscope(c.at("gyroscope"))};
}

class CalibrateFormats : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir(FreshTempDir("calibrate_formats"));
    fs::create_directories(dir_->path());
    recording_ = new RecordedLog(SimulatedRecording());
    WriteFileAtomically(*dir_ / "joined.csv", Rows(*recording_, 0, -1));
    joined_ = new Calibrated(Calibrate(CountsImuArgs(*dir_ / "joined.csv", *dir_ / "j")));
  }
  static void TearDownTestSuite() {
    delete joined_;
    delete recording_;
    delete dir_;
  }
  static TempDir* dir_;
  static RecordedLog* recording_;
  static Calibrated* joined_;
};
TempDir* CalibrateFormats::dir_ = nullptr;
RecordedLog* CalibrateFormats::recording_ = nullptr;
Calibrated* CalibrateFormats::joined_ = nullptr;

// A EuRoC file calibrates with no --units, --columns or --time-unit: the header's
// units choose the columns (accelerometer 0,4,5,6, gyroscope 0,1,2,3) and say SI,
// its [ns] the time. It is the joined log's recording: its SF and angles are the
// same (SF relative to the nominal scale there, to 1 here), to within what the
// conversion leaves: 17 digits of each reading, the times rounded to 1 ns and held as
// doubles near 1.4e9 s (2.4e-7 s, 2.4e-5 of a period: the gyroscope's integrated
// rotation moves by that fraction of a ~1 rad turn, ~1e-4 of its sigma here), so a
// thousandth of each parameter's sigma bounds it.
TEST_F(CalibrateFormats, AEurocLogCalibratesWithoutUnitsOrColumns) {
  WriteFileAtomically(*dir_ / "euroc.csv", EurocRows(*recording_));
  const Calibrated euroc = Calibrate(ImuArgs(*dir_ / "euroc.csv", *dir_ / "e"));
  for (int j : {estimators::kSfX, estimators::kSfY, estimators::kSfZ,
                estimators::kThetaYz, estimators::kThetaZy, estimators::kThetaZx}) {
    EXPECT_NEAR(euroc.accelerometer.parameters[j], joined_->accelerometer.parameters[j],
                1e-3 * joined_->accelerometer.standard_deviation[j])
        << estimators::ParamName(j);
  }
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    if (j >= estimators::kBiasX && j <= estimators::kBiasZ) continue;  // other units
    EXPECT_NEAR(euroc.gyroscope.parameters[j], joined_->gyroscope.parameters[j],
                1e-3 * joined_->gyroscope.standard_deviation[j])
        << estimators::GyroParamName(j);
  }
  const std::string report = ReadFile(*dir_ / "e" / "report.md");
  EXPECT_NE(report.find("columns 0,4,5,6 by the units of the header"), std::string::npos);
  EXPECT_NE(report.find("ns (from the header)"), std::string::npos);
}

// The accelerometer (even rows) and the gyroscope (odd rows, 5 ms later) in files of
// their own give the joined log's calibration: the accelerometer's fit is the same
// data (its intervals found alike), to a hundredth of its sigma; the gyroscope's
// samples are others, interpolated, so the two estimates differ by their noise:
// independent at most, sd <= sqrt(2) sigma, and k = 4.5 of that bounds it.
TEST_F(CalibrateFormats, SeparateFilesGiveTheJoinedLogsCalibration) {
  WriteFileAtomically(*dir_ / "accel.csv", "t,ax,ay,az\n" + Rows(*recording_, 0, 0));
  WriteFileAtomically(*dir_ / "gyro.csv", "t,gx,gy,gz\n" + Rows(*recording_, 1, 1));
  CalibrateArgs args = CountsImuArgs(*dir_ / "accel.csv", *dir_ / "s");
  args.gyro_log = (*dir_ / "gyro.csv").string();
  const Calibrated separate = Calibrate(args);
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_NEAR(separate.accelerometer.parameters[j],
                joined_->accelerometer.parameters[j],
                0.01 * joined_->accelerometer.standard_deviation[j])
        << estimators::ParamName(j);
  }
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_NEAR(separate.gyroscope.parameters[j], joined_->gyroscope.parameters[j],
                4.5 * std::sqrt(2.0) * joined_->gyroscope.standard_deviation[j])
        << estimators::GyroParamName(j);
  }
  const std::string report = ReadFile(*dir_ / "s" / "report.md");
  EXPECT_NE(report.find("interpolated linearly onto the accelerometer's times"),
            std::string::npos);
}

// The file a log object of calibration.json names is that file: its path, size and
// digest; its columns as given.
void ExpectNamesTheFile(const json& log, const fs::path& file,
                        const std::string& columns) {
  EXPECT_EQ(log.at("path"), file.string());
  EXPECT_EQ(log.at("bytes"), fs::file_size(file));
  EXPECT_EQ(log.at("sha256"), FileSha256Hex(file));
  EXPECT_EQ(log.at("columns"), columns);
}

// calibration.json names the file each sensor was calibrated from: with --gyro-log
// the gyroscope's own file, and the top level the accelerometer's; from one log, that
// log for both, its columns at the top level both sensors'.
TEST_F(CalibrateFormats, TheCalibrationNamesEachSensorsFile) {
  WriteFileAtomically(*dir_ / "accel.csv", "t,ax,ay,az\n" + Rows(*recording_, 0, 0));
  WriteFileAtomically(*dir_ / "gyro.csv", "t,gx,gy,gz\n" + Rows(*recording_, 1, 1));
  CalibrateArgs args = CountsImuArgs(*dir_ / "accel.csv", *dir_ / "named");
  args.gyro_log = (*dir_ / "gyro.csv").string();
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const json two = json::parse(ReadFile(*dir_ / "named" / "calibration.json"));
  ExpectNamesTheFile(two.at("log"), *dir_ / "accel.csv", "0,1,2,3");
  ExpectNamesTheFile(two.at("accelerometer").at("log"), *dir_ / "accel.csv", "0,1,2,3");
  ExpectNamesTheFile(two.at("gyroscope").at("log"), *dir_ / "gyro.csv", "0,1,2,3");
  const json one = json::parse(ReadFile(*dir_ / "j" / "calibration.json"));
  ExpectNamesTheFile(one.at("log"), *dir_ / "joined.csv", "0,1,2,3 and 0,4,5,6");
  ExpectNamesTheFile(one.at("gyroscope").at("log"), *dir_ / "joined.csv", "0,4,5,6");
}

// A calibration made from two files corrects each file with --sensor: without it the
// two sensors would read the same columns (refused, naming the flag); each file
// keeps its rows, and its corrected accelerometer reads g in the first (static)
// row to its noise (4.7 mg per sample: 5 % is > 10 sigma), the gyroscope near 0
// (0.6 deg/s per sample: 5 deg/s is > 8 sigma). --sensor of a sensor the file does
// not hold is refused naming what it holds.
TEST_F(CalibrateFormats, ATwoFileCalibrationAppliesToEachFileWithSensor) {
  WriteFileAtomically(*dir_ / "accel.csv", "t,ax,ay,az\n" + Rows(*recording_, 0, 0));
  WriteFileAtomically(*dir_ / "gyro.csv", "t,gx,gy,gz\n" + Rows(*recording_, 1, 1));
  CalibrateArgs args = CountsImuArgs(*dir_ / "accel.csv", *dir_ / "two");
  args.gyro_log = (*dir_ / "gyro.csv").string();
  Calibrate(args);
  const std::string calibration = (*dir_ / "two" / "calibration.json").string();
  const auto apply = [&](const std::string& log, std::optional<LogSensor> sensor) {
    ApplyArgs a{calibration,
                (*dir_ / log).string(),
                (*dir_ / ("applied_" + log)).string(),
                "",
                "mpcal apply",
                std::nullopt,
                std::nullopt,
                sensor};
    return ApplyCommand(a);
  };
  try {
    apply("accel.csv", std::nullopt);
    ADD_FAILURE() << "applied both sensors to one file's columns";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--sensor accelerometer"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(apply("accel.csv", LogSensor::kAccelerometer), kExitOk);
  ASSERT_EQ(apply("gyro.csv", LogSensor::kGyroscope), kExitOk);
  const RecordedLog accel = ReadRecordedLog(*dir_ / "applied_accel.csv", {"0,1,2,3"});
  const RecordedLog gyro = ReadRecordedLog(*dir_ / "applied_gyro.csv", {"0,1,2,3"});
  EXPECT_EQ(accel.t.size(), (recording_->t.size() + 1) / 2);
  EXPECT_EQ(gyro.t.size(), recording_->t.size() / 2);
  EXPECT_NEAR(accel.series[0].front().norm(), 9.80665, 0.05 * 9.80665);
  EXPECT_LT(gyro.series[0].front().norm(), DegToRad(5.0));

  CalibrateArgs one = CountsImuArgs(*dir_ / "accel.csv", *dir_ / "one");
  one.request.sensor = CalibrationSensor::kAccelerometer;
  one.gyro_nominal_scale.clear();
  ASSERT_EQ(CalibrateCommand(one), kExitOk);
  ApplyArgs wrong{(*dir_ / "one" / "calibration.json").string(),
                  (*dir_ / "accel.csv").string(),
                  (*dir_ / "wrong.csv").string(),
                  "",
                  "mpcal apply",
                  std::nullopt,
                  std::nullopt,
                  LogSensor::kGyroscope};
  try {
    ApplyCommand(wrong);
    ADD_FAILURE() << "applied a gyroscope the file does not hold";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("calibrates the accelerometer only"),
              std::string::npos)
        << e.what();
  }
}

// What the two-file form refuses: --gyro-log for one sensor, --gyro-columns without
// it, --columns of seven with it; and a unit-less log without --units says which
// flag is missing.
TEST_F(CalibrateFormats, TheFlagsOfTheFormsNameThemselves) {
  const auto error_of = [](const CalibrateArgs& args) -> std::string {
    try {
      CalibrateCommand(args);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  CalibrateArgs one = CountsImuArgs(*dir_ / "joined.csv", *dir_ / "x");
  one.request.sensor = CalibrationSensor::kAccelerometer;
  one.gyro_nominal_scale.clear();
  one.gyro_log = (*dir_ / "joined.csv").string();
  EXPECT_NE(error_of(one).find("a gyroscope's own file is for --sensor imu"),
            std::string::npos);
  CalibrateArgs columns = CountsImuArgs(*dir_ / "joined.csv", *dir_ / "x");
  columns.gyro_columns = "0,1,2,3";
  EXPECT_NE(error_of(columns).find("--gyro-columns names the columns of --gyro-log"),
            std::string::npos);
  CalibrateArgs seven = CountsImuArgs(*dir_ / "joined.csv", *dir_ / "x");
  seven.gyro_log = (*dir_ / "joined.csv").string();
  seven.columns = "0,1,2,3,4,5,6";
  EXPECT_NE(error_of(seven).find("column spec '0,1,2,3,4,5,6': needs 4 entries"),
            std::string::npos);
  CalibrateArgs unitless = CountsImuArgs(*dir_ / "joined.csv", *dir_ / "x");
  unitless.units.reset();
  EXPECT_NE(error_of(unitless).find("--units: not given, and the header of"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(*dir_ / "x"));
}

}  // namespace
}  // namespace mpcal::experiments::testing
