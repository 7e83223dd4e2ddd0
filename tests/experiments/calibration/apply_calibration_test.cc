// SPDX-License-Identifier: BSD-3-Clause
// `mpcal apply` (ApplyCalibration) on the log a calibration came from, and the
// rejections of ParseCalibrationFile.
#include "experiments/calibration/apply_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/calibration/calibration_file.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

using nlohmann::json;

// Statistical tolerances: 5 standard deviations; the seed is the study's, fixed.
constexpr double kK = 5.0;

struct Calibrated {
  SimulatedRecording recording;
  CalibrationRequest request;
  CalibrationResult result;
  std::string json_text;
};

// log_handheld.yaml at 20 poses (raw counts, jitter), calibrated from its
// accelerometer columns.
Calibrated CalibrateHandheld() {
  const StudyConfig study = ExampleStudy("log_handheld.yaml", kShortHandheld);
  Calibrated c{
      SimulateRecording(study, study.seed), AccelerometerCountsRequest(), {}, {}};
  c.result =
      CalibrateLog(c.recording.log.t, c.recording.log.series[0], c.request, "imu.csv");
  CalibrationProvenance provenance;
  provenance.columns = "0,1,2,3";
  c.json_text = CalibrationJson(c.result, provenance);
  return c;
}

const Calibrated& Handheld() {
  static const Calibrated c = CalibrateHandheld();
  return c;
}

// Every row stays, with its time and the gyroscope's columns as written; the
// accelerometer's three become x = matrix (l - offset).
TEST(ApplyCalibration, KeepsEveryRowItsTimeAndTheOtherColumns) {
  const Calibrated& c = Handheld();
  const std::string applied =
      ApplyCalibration(ParseCalibrationFile(c.json_text, "calibration.json"),
                       c.recording.text, "imu.csv", "", "made by: a test");
  const std::vector<std::string> in = DataLines(c.recording.text);
  const std::vector<std::string> out = DataLines(applied);
  ASSERT_EQ(out.size(), in.size());
  EXPECT_EQ(out[0], in[0]);  // the header t,ax,ay,az,gx,gy,gz
  for (std::size_t k = 1; k < in.size(); ++k) {
    const std::vector<std::string> a = Fields(in[k]), b = Fields(out[k]);
    ASSERT_EQ(a.size(), 7u);
    ASSERT_EQ(b.size(), 7u) << out[k];
    EXPECT_EQ(b[0], a[0]) << "row " << k;
    for (std::size_t g = 4; g < 7; ++g) EXPECT_EQ(b[g], a[g]) << "row " << k;
  }
}

// In each used interval the calibrated norm averages to K. A sample's norm is
// |K u + e| = K + u.e + |e_perp|^2 / (2K) + ..., e the white noise (sd sigma per axis,
// the measured one), so the mean of N is K + sigma^2 / K on average (two
// perpendicular axes) with sd sigma / sqrt(N); the calibration's own error moves the
// interval's norm by its fit residual, of the same sd at most (sqrt(1 - h_i) of it).
// |mean - K| <= kK sqrt(2) sigma / sqrt(N) + sigma^2 / K, and %.9g's rounding of x
// (5e-9 relative) is far below.
TEST(ApplyCalibration, TheCalibratedNormIsKInTheStaticIntervals) {
  const Calibrated& c = Handheld();
  const std::string applied =
      ApplyCalibration(ParseCalibrationFile(c.json_text, "calibration.json"),
                       c.recording.text, "imu.csv", "", "made by: a test");
  const RecordedLog log = ParseRecordedLog(applied, "applied.csv", {"0,1,2,3"});
  const double K = c.result.setup.reference, sigma = c.result.sigma;
  ASSERT_GE(c.result.used.size(), 10u);
  for (const std::size_t i : c.result.used) {
    const LogInterval& in = c.result.intervals[i];
    double sum = 0.0;
    for (std::size_t k = in.begin; k < in.end; ++k) sum += log.series[0][k].norm();
    const double n = static_cast<double>(in.samples);
    EXPECT_NEAR(sum / n, K,
                kK * std::sqrt(2.0) * sigma / std::sqrt(n) + sigma * sigma / K)
        << "interval " << in.start_s << " .. " << in.end_s << " s";
  }
}

void ExpectApplyRefused(const std::string& log, const std::vector<std::string>& parts) {
  const Calibrated& c = Handheld();
  try {
    ApplyCalibration(ParseCalibrationFile(c.json_text, "calibration.json"), log, "in.csv",
                     "", "made by: a test");
    ADD_FAILURE() << "applied";
  } catch (const ConfigError& e) {
    for (const std::string& part : parts) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

// A log apply wrote is refused by its own comment, wherever that comment stands
// among the leading ones and with CRLF line ends; without the comments, its
// readings (m/s^2 through a correction of counts: a norm of ~190 m/s^2) are far
// outside the calibration's gravity, as are the counts read by a calibration of
// m/s^2's scale (one 300th of them) and a log in g.
TEST(ApplyCalibration, RefusesAnAlreadyCalibratedLogAndReadingsOutOfRange) {
  const Calibrated& c = Handheld();
  const std::string applied = ApplyCalibration(
      ParseCalibrationFile(c.json_text, "calibration.json"), c.recording.text, "imu.csv",
      "", "made by: mpcal apply cal.json x");
  ExpectApplyRefused(applied, {"in.csv:2: the log is already calibrated by 'mpcal "
                               "apply cal.json x'",
                               ": x = matrix (l - offset) in m/s^2"});
  std::string crlf;
  for (const std::string& line : Lines(applied)) crlf += line + "\r\n";
  ExpectApplyRefused("# a lab's own comment\r\n" + crlf,
                     {"in.csv:3: the log is already calibrated"});
  std::string rows;
  for (const std::string& line : DataLines(applied)) rows += line + "\n";
  ExpectApplyRefused(rows, {"median norm of 1", "times the calibration's gravity 9.80665",
                            "is this log in counts"});
  std::string in_g = "t,ax,ay,az,gx,gy,gz\n";
  for (const std::string& line : DataLines(applied)) {
    const std::vector<std::string> f = Fields(line);
    if (f[0] == "t") continue;
    in_g += f[0] + "," + std::to_string(32768 + std::stod(f[1]) / 9.80665) + "," +
            std::to_string(32768 + std::stod(f[2]) / 9.80665) + "," +
            std::to_string(32768 + std::stod(f[3]) / 9.80665) + ",0,0,0\n";
  }
  ExpectApplyRefused(in_g, {"in.csv: the corrected accelerometer readings"});
}

// The log's rows under a header whose accelerometer columns (1, 2, 3) declare `unit`.
std::string WithAccelerometerUnit(const std::string& unit) {
  std::string log =
      "t [s],ax [" + unit + "],ay [" + unit + "],az [" + unit + "],gx,gy,gz\n";
  for (const std::string& line : DataLines(Handheld().recording.text)) {
    if (Fields(line)[0] != "t") log += line + "\n";
  }
  return log;
}

// A header that declares other units for the calibration's columns than the log it
// was made from (counts), or a gyroscope's unit, is refused naming both; the units it
// was made from, or a unit outside the table, are applied as before.
TEST(ApplyCalibration, RefusesAHeaderThatDeclaresOtherUnits) {
  ExpectApplyRefused(WithAccelerometerUnit("m s^-2"),
                     {"in.csv: its header declares the accelerometer's columns ax, ay, "
                      "az in m s^-2 (mps2)",
                      "made from a log in counts"});
  ExpectApplyRefused(WithAccelerometerUnit("mg"), {"in mg (mg)", "in counts"});
  ExpectApplyRefused(WithAccelerometerUnit("rad/s"), {"in rad/s (rps)", "in counts"});
  const std::vector<AppliedCalibration> calibration =
      ParseCalibrationFile(Handheld().json_text, "calibration.json");
  for (const std::string unit : {"counts", "LSB", "V"}) {
    EXPECT_NO_THROW(ApplyCalibration(calibration, WithAccelerometerUnit(unit), "in.csv",
                                     "", "made by: a test"))
        << unit;
  }
}

// ParseCalibrationFile of calibration.json with one change, and the field its error
// must name.
void ExpectRejected(const std::string& text, const std::string& field) {
  try {
    ParseCalibrationFile(text, "cal.json");
    ADD_FAILURE() << "accepted; expected an error naming " << field;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("calibration file 'cal.json'"), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(ParseCalibrationFile, ReadsWhatCalibrationJsonWrites) {
  const Calibrated& c = Handheld();
  const std::vector<AppliedCalibration> both =
      ParseCalibrationFile(c.json_text, "cal.json");
  ASSERT_EQ(both.size(), 1u);
  const AppliedCalibration& a = both.front();
  EXPECT_EQ(a.sensor, LogSensor::kAccelerometer);
  EXPECT_EQ(a.columns, "0,1,2,3");
  EXPECT_EQ(a.log_unit, "counts");
  const estimators::CalibrationModel model(c.result.estimate.xi);
  // x = T^-1 (G l - b) exactly at l = offset + G^-1 T K u, to rounding (1e-12 K).
  const Eigen::Vector3d u = Eigen::Vector3d(1, 2, 3).normalized();
  const double K = c.result.setup.reference;
  const Eigen::Vector3d l =
      a.offset + c.result.setup.scale.FromSi(model.Forward(K * u) - model.bias());
  EXPECT_LE((a.matrix * (l - a.offset) - K * u).norm(), 1e-12 * K);
}

TEST(ParseCalibrationFile, NamesTheFieldItRejects) {
  const json good = json::parse(Handheld().json_text);
  json j = good;
  j.erase("correction");
  ExpectRejected(j.dump(), "no field 'correction'");
  j = good;
  j["correction"].erase("offset");
  ExpectRejected(j.dump(), "no field 'offset'");
  j = good;
  j["correction"]["matrix"][1][2] = nullptr;  // NaN as nlohmann writes it
  ExpectRejected(j.dump(), "correction.matrix row 1 must be a finite number");
  j = good;
  j["correction"]["offset"][0] = "32768";
  ExpectRejected(j.dump(), "correction.offset must be a finite number");
  j = good;
  j["correction"]["matrix"][2] = j["correction"]["matrix"][0];
  ExpectRejected(j.dump(), "correction.matrix is singular");
  j = good;
  j["log"].erase("columns");
  ExpectRejected(j.dump(), "no field 'columns'");
  ExpectRejected(good.dump().substr(0, 100), "not JSON");
  ExpectRejected("[1, 2, 3]", "not an mpcal calibration");
  for (const json& version : {json(0), json(3), json(1.5), json("2")}) {
    j = good;
    j["format_version"] = version;
    ExpectRejected(j.dump(), "format_version must be 1 to 2");
  }
}

// Version 2 renamed the bias and sigma0 keys; the correction a version 1 file carries
// is the same, so it still applies, to the same numbers.
TEST(ParseCalibrationFile, AppliesAVersion1File) {
  json j = json::parse(Handheld().json_text);
  ASSERT_EQ(j["format_version"], 2);
  const std::vector<AppliedCalibration> now = ParseCalibrationFile(j.dump(), "cal.json");
  j["format_version"] = 1;
  const std::vector<AppliedCalibration> v1 = ParseCalibrationFile(j.dump(), "cal.json");
  ASSERT_EQ(v1.size(), now.size());
  EXPECT_EQ(v1.front().matrix, now.front().matrix);
  EXPECT_EQ(v1.front().offset, now.front().offset);
}

// A number beyond a double in the text (1e999): the JSON reader refuses it, naming
// the text (JSON itself has no non-finite numbers; nlohmann writes NaN as null).
TEST(ParseCalibrationFile, RejectsANumberBeyondADouble) {
  json j = json::parse(Handheld().json_text);
  j["correction"]["offset"][2] = 12345.0;
  std::string text = j.dump();
  const std::size_t at = text.find("12345.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "1e999");
  ExpectRejected(text, "not JSON");
  ExpectRejected(text, "1e999");
}

}  // namespace
}  // namespace mpcal::experiments::testing
