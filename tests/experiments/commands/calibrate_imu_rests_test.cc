// SPDX-License-Identifier: BSD-3-Clause
// `mpcal calibrate --sensor imu` then `mpcal apply` on a simulated raw-count handheld
// log: the applied gyroscope's mean over every static interval of rests.csv is that
// file's mean, and reads zero within its noise (gyro_rests.h), for both bias sources;
// calibration.json's bias_from says which was used. motions.csv has every motion,
// the left-out ones without a misfit; imu.yaml gives the white noise the log has.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "experiments/commands/apply_command.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "tests/experiments/calibration/simulated_calibration.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

struct RestRow {
  double start_s = 0.0, end_s = 0.0;
  Eigen::Vector3d mean_dps, sd_dps;
  bool reads_zero = false;
};

std::vector<RestRow> ReadRests(const fs::path& csv) {
  std::vector<RestRow> rows;
  const std::vector<std::string> lines = DataLines(ReadFile(csv));
  for (std::size_t k = 1; k < lines.size(); ++k) {  // after the header
    const std::vector<std::string> f = Fields(lines[k]);
    EXPECT_EQ(f.size(), 15u) << lines[k];
    if (f.size() != 15u) continue;
    RestRow r{.start_s = std::stod(f[1]),
              .end_s = std::stod(f[2]),
              .mean_dps = {std::stod(f[4]), std::stod(f[5]), std::stod(f[6])},
              .sd_dps = {std::stod(f[7]), std::stod(f[8]), std::stod(f[9])},
              .reads_zero = f[14] == "true"};
    rows.push_back(r);
  }
  return rows;
}

// log_imu.yaml shortened to 16 poses, raw counts with jitter, with `misfit` (a study
// override, or none): `simulate-log`'s text in dir / name.
fs::path WriteImuLog(const fs::path& dir, const std::string& misfit = "",
                     const std::string& name = "imu.csv") {
  std::vector<std::string> overrides = {"positions=fibonacci:16",
                                        "log.initial_static_s=35"};
  if (!misfit.empty()) overrides.push_back(misfit);
  const StudyConfig study = ExampleStudy("log_imu.yaml", overrides);
  const SimulatedLogFiles files =
      SimulateLog(study, "log_imu.yaml", study.seed, "made by: a test");
  fs::create_directories(dir);
  WriteFileAtomically(dir / name, files.log);
  return dir / name;
}

CalibrateArgs ImuArgs(const fs::path& log, const fs::path& out) {
  CalibrateArgs a;
  a.log = log.string();
  a.request.sensor = CalibrationSensor::kImu;
  a.units = LogUnit::kCounts;
  a.nominal_scale = {300.0};
  a.gyro_nominal_scale = {100.0};
  a.out = out.string();
  a.trials = 0;
  a.command_line = "mpcal calibrate " + a.log;
  return a;
}

// The gyroscope's section of the calibration.json in `out`.
nlohmann::json GyroscopeJson(const fs::path& out) {
  return nlohmann::json::parse(ReadFile(out / "calibration.json")).at("gyroscope");
}

// The applied log's gyro columns (4, 5, 6 in rad/s) averaged over [start, end]: the
// same samples the rest's mean was taken over. rests.csv prints %.9g of deg/s and
// the applied log %.9g of rad/s: a relative 1e-8 of each sample's |w| <~ 0.05 rad/s
// at rest, so 1e-9 deg/s bounds the difference with room.
TEST(CalibrateImuRests, AppliedGyroReadsZeroInEveryRestForEachBiasSource) {
  const TempDir dir = FreshTempDir("calibrate_imu_rests");
  const fs::path log = WriteImuLog(dir.path());
  for (const std::string source : {"all-rests", "initial-rest"}) {
    CalibrateArgs args = ImuArgs(log, dir.path() / source);
    args.request.gyro_bias = source == "all-rests"
                                 ? estimators::GyroBiasSource::kAllRests
                                 : estimators::GyroBiasSource::kInitialRest;
    ASSERT_EQ(CalibrateCommand(args), kExitOk);
    const fs::path out = dir.path() / source;
    const nlohmann::json gyro = GyroscopeJson(out);
    const std::string bias_from = gyro.at("bias_from");
    EXPECT_NE(bias_from.find("--gyro-bias " + source), std::string::npos) << bias_from;
    const std::vector<RestRow> rests = ReadRests(out / "rests.csv");
    ASSERT_EQ(rests.size(), 16u);
    EXPECT_EQ(gyro.at("rests").at("reading_zero"), 16);
    if (source == "initial-rest") {
      EXPECT_NE(bias_from.find(NumberText(rests[0].start_s)), std::string::npos)
          << bias_from;
      EXPECT_EQ(rests[0].mean_dps, Eigen::Vector3d::Zero());
    }
    ApplyArgs a{(out / "calibration.json").string(),
                log.string(),
                (out / "applied.csv").string(),
                "",
                "mpcal apply",
                {},
                {},
                {}};
    ASSERT_EQ(ApplyCommand(a), kExitOk);
    const RecordedLog applied =
        ReadRecordedLog((out / "applied.csv").string(), {"0,4,5,6"});
    for (const RestRow& r : rests) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (std::size_t k = 0; k < applied.t.size(); ++k) {
        if (applied.t[k] < r.start_s || applied.t[k] > r.end_s) continue;
        sum += applied.series[0][k];
        ++n;
      }
      const Eigen::Vector3d mean_dps = sum / n * kDegPerRad;
      EXPECT_LT((mean_dps - r.mean_dps).cwiseAbs().maxCoeff(), 1e-9) << r.start_s;
      const Eigen::Vector3d bound = 3.0 * r.sd_dps.array() + RadToDeg(kEarthRateRadPerS);
      EXPECT_TRUE((mean_dps.cwiseAbs().array() <= bound.array()).all())
          << source << " rest at " << r.start_s << ": " << mean_dps.transpose();
      EXPECT_TRUE(r.reads_zero);
    }
  }
}

// --gyro-full-scale-dps 100 on a log whose moves turn faster: the motions that reach
// 98 % of it are left out of the fit, listed in calibration.json within the log's
// span, and the fit still converges on the others.
TEST(CalibrateImuRests, MotionsAtTheFullScaleAreLeftOutAndListed) {
  const TempDir dir = FreshTempDir("calibrate_imu_full_scale");
  const fs::path log = WriteImuLog(dir.path());
  CalibrateArgs args = ImuArgs(log, dir.path() / "out");
  args.gyro_full_scale_dps = 100.0;
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const nlohmann::json gyro = GyroscopeJson(dir.path() / "out");
  const nlohmann::json& left_out = gyro.at("motions_left_out");
  ASSERT_GT(left_out.size(), 0u);
  EXPECT_LT(left_out.size(), 15u);
  for (const nlohmann::json& m : left_out) {
    EXPECT_LT(m.at("start_s").get<double>(), m.at("end_s").get<double>());
    EXPECT_GT(m.at("clipped_samples").get<int>(), 0);
  }
  const int residuals = gyro.at("residuals");
  EXPECT_EQ(residuals, 2 * (15 - static_cast<int>(left_out.size())) + 3 * 16);
  const std::string report = ReadFile(dir.path() / "out" / "report.md");
  EXPECT_NE(report.find("left out of its fit"), std::string::npos);
  EXPECT_NE(report.find("Gyroscope over the motions"), std::string::npos);

  // motions.csv: one row per motion (15 between 16 rests), the left-out ones as in
  // calibration.json with empty misfit cells; p = exp(-chi2 / 2) to the 9 digits
  // both are written with (a relative 1e-8, and chi2 / 2 times that for p).
  const std::vector<std::string> lines =
      DataLines(ReadFile(dir.path() / "out" / "motions.csv"));
  ASSERT_EQ(lines.size(), 16u);
  EXPECT_EQ(lines[0],
            "motion,start_s,end_s,samples,peak_rate_dps,left_out,misfit_deg,sd_deg,"
            "chi2,p_value");
  std::size_t left = 0;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    ASSERT_EQ(std::count(lines[k].begin(), lines[k].end(), ','), 9) << lines[k];
    std::vector<std::string> f = Fields(lines[k]);
    f.resize(10);  // the split leaves out trailing empty cells
    EXPECT_LT(std::stod(f[1]), std::stod(f[2]));
    EXPECT_GT(std::stod(f[4]), 0.0);
    if (f[5] == "true") {
      ++left;
      EXPECT_TRUE(f[6].empty() && f[9].empty()) << lines[k];
      // an axis at >= 98 % of the 100 deg/s: the corrected norm is at least that
      // less the scale factors' 0.3 % (the frame rotation keeps the norm)
      EXPECT_GE(std::stod(f[4]), 97.5) << lines[k];
      continue;
    }
    const double chi2 = std::stod(f[8]), p = std::stod(f[9]);
    EXPECT_GE(chi2, 0.0);
    EXPECT_NEAR(p, std::exp(-chi2 / 2.0), 1e-8 * (1.0 + chi2) * p + 1e-300);
    EXPECT_GT(std::stod(f[7]), 0.0);
  }
  EXPECT_EQ(left, left_out.size());
}

// imu.yaml of `calibrate --sensor imu`: the white noise densities the log was made
// with (4.7 mg and 0.6 deg/s per sample at 100 Hz, sigma / sqrt(fs)), from the
// pooled per-sample sigma of 16 rests x ~250 samples x 3 axes (~12000 degrees of
// freedom: a relative standard error 1 / sqrt(2 dof) = 0.65 %); the tolerance 3 %
// is 4.6 of it. No random walk is measured by the diagonal fit: 0, said.
TEST(CalibrateImuRests, ImuYamlGivesTheLogsWhiteNoiseDensities) {
  const TempDir dir = FreshTempDir("calibrate_imu_yaml");
  const fs::path log = WriteImuLog(dir.path());
  ASSERT_EQ(CalibrateCommand(ImuArgs(log, dir.path() / "out")), kExitOk);
  const std::string text = ReadFile(dir.path() / "out" / "imu.yaml");
  const YAML::Node yaml = YAML::Load(text);
  const double accel = 4.7e-3 * 9.80665 / std::sqrt(100.0);
  const double gyro = DegToRad(0.6) / std::sqrt(100.0);
  EXPECT_NEAR(yaml["accelerometer_noise_density"].as<double>(), accel, 0.03 * accel);
  EXPECT_NEAR(yaml["gyroscope_noise_density"].as<double>(), gyro, 0.03 * gyro);
  EXPECT_EQ(yaml["accelerometer_random_walk"].as<double>(), 0.0);
  EXPECT_EQ(yaml["gyroscope_random_walk"].as<double>(), 0.0);
  EXPECT_NEAR(yaml["update_rate"].as<double>(), 100.0, 0.5);
  EXPECT_NE(text.find("not measured"), std::string::npos);
  EXPECT_NE(text.find("made by: mpcal calibrate"), std::string::npos);
}

// A log whose gyroscope's stream is 40 ms late (log.gyroscope_late_s): the offset is
// estimated, its 95 % interval holds 40 ms (one seed: a check of the path, the
// coverage is stream_offset_test's), it is applied and said in the report; with
// --gyro-time-offset none nothing is estimated; a given one is applied as given.
TEST(CalibrateImuRests, TheGyroscopesTimeOffsetIsEstimatedAndApplied) {
  const TempDir dir = FreshTempDir("calibrate_imu_time_offset");
  WriteImuLog(dir.path(), "log.gyroscope_late_s=0.04", "late.csv");
  const auto offset_of = [&](const std::string& flag, const std::string& out) {
    CalibrateArgs args = ImuArgs(dir.path() / "late.csv", dir.path() / out);
    args.gyro_time_offset = flag;
    EXPECT_EQ(CalibrateCommand(args), kExitOk) << flag;
    return GyroscopeJson(dir.path() / out).at("time_offset");
  };
  const nlohmann::json estimated = offset_of("", "estimated");
  const double lo = estimated.at("interval_95_s")[0],
               hi = estimated.at("interval_95_s")[1];
  EXPECT_LE(lo, 0.04);
  EXPECT_GE(hi, 0.04);
  EXPECT_EQ(estimated.at("applied_s").get<double>(),
            estimated.at("estimate_s").get<double>());
  EXPECT_EQ(estimated.at("motions").get<int>(), 15);
  EXPECT_NE(
      ReadFile(dir.path() / "estimated" / "report.md").find("applied before the fit"),
      std::string::npos);

  const nlohmann::json none = offset_of("none", "none");
  EXPECT_EQ(none.at("applied_s").get<double>(), 0.0);
  EXPECT_FALSE(none.contains("estimate_s"));
  const nlohmann::json given = offset_of("0.04", "given");
  EXPECT_EQ(given.at("applied_s").get<double>(), 0.04);
  EXPECT_NE(given.at("from").get<std::string>().find("given"), std::string::npos);
}

// --latitude-deg on a log with the Earth's rate at 48 deg: calibration.json says the
// rate was modelled, with one heading a chain of poses (one more for each motion left
// out), bias_from says so, and each rest's mean in rests.csv is the applied mean less
// the modelled rate, which reads zero by the rule without the Earth's allowance.
TEST(CalibrateImuRests, TheEarthsRateIsModelledAtTheGivenLatitude) {
  const TempDir dir = FreshTempDir("calibrate_imu_earth_rate");
  CalibrateArgs args =
      ImuArgs(WriteImuLog(dir.path(), "log.site_latitude_deg=48", "earth.csv"),
              dir.path() / "out");
  args.latitude_deg = 48.0;
  ASSERT_EQ(CalibrateCommand(args), kExitOk);
  const nlohmann::json gyro = GyroscopeJson(dir.path() / "out");
  const nlohmann::json& earth = gyro.at("earth_rate");
  EXPECT_NEAR(earth.at("latitude_deg").get<double>(), 48.0, 1e-12);  // via radians
  EXPECT_EQ(earth.at("chains").size(), 1 + gyro.at("motions_left_out").size());
  for (const nlohmann::json& chain : earth.at("chains")) {
    EXPECT_GT(chain.at("standard_deviation_deg").get<double>(), 0.0);
  }
  EXPECT_NE(gyro.at("bias_from").get<std::string>().find("latitude 48 deg"),
            std::string::npos);
  EXPECT_EQ(gyro.at("rests").at("rule").get<std::string>(),
            "|mean - Earth's rate| <= 3 sd on every axis");
  const std::vector<RestRow> rests = ReadRests(dir.path() / "out" / "rests.csv");
  ASSERT_EQ(rests.size(), 16u);
  for (const RestRow& r : rests) {
    EXPECT_TRUE(r.reads_zero) << r.start_s;
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
