// SPDX-License-Identifier: BSD-3-Clause
// `calibrate --sensor imu` predicts both sensors: it writes the log's motion
// (motion.csv) and a design.yaml with the gyroscope by integration on it, which
// `mpcal crlb` and `mpcal run` take from another folder (motion.csv resolved
// relative to design.yaml, as positions.csv is), and report.md shows the gyroscope's
// predicted RMS beside its σ. The mpcal binary runs as a child process.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/config/study_yaml.h"
#include "sim/recorded_motion.h"
#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// log_imu.yaml at 12 poses of 3 s (a raw-count log of ~81 s at 100 Hz, +-10 %
// jitter, handheld moves, 45 s static first), calibrated with `trials` trials.
void CalibratedImu(const fs::path& dir, const std::string& trials,
                   const std::vector<std::string>& more = {}) {
  fs::create_directories(dir);
  const MpcalOutcome log =
      RunMpcalBinary({"simulate-log", "log_imu", "--set", "positions=fibonacci:12",
                      "--set", "samples_per_position=300", "--out", "imu.csv"},
                     dir);
  ASSERT_EQ(log.status, 0) << log.error;
  std::vector<std::string> args = {"calibrate",
                                   "imu.csv",
                                   "--sensor",
                                   "imu",
                                   "--units",
                                   "counts",
                                   "--nominal-scale",
                                   "300",
                                   "--gyro-nominal-scale",
                                   "100",
                                   "--trials",
                                   trials,
                                   "--out",
                                   "cal"};
  args.insert(args.end(), more.begin(), more.end());
  const MpcalOutcome cal = RunMpcalBinary(args, dir);
  ASSERT_EQ(cal.status, 0) << cal.error;
}

TEST(CalibrateImuPrediction, DesignAndMotionCoverTheGyroscopeForRunAndCrlb) {
  const TempDir dir = FreshTempDir("calibrate_imu_prediction");
  CalibratedImu(dir.path(), "20");
  const fs::path cal = dir.path() / "cal";
  const std::string design = ReadFile(cal / "design.yaml");
  EXPECT_NE(design.find("motion: motion.csv"), std::string::npos) << design;
  EXPECT_NE(design.find("method: integration"), std::string::npos) << design;
  const sim::RecordedMotion motion =
      sim::ReadRecordedMotionCsv((cal / "motion.csv").string());
  EXPECT_EQ(motion.rests.size(), 12u);
  const StudyConfig study = LoadStudyConfig((cal / "design.yaml").string());
  ASSERT_EQ(study.sensors.size(), 2u);
  EXPECT_TRUE(study.sensors[1].integration);
  EXPECT_EQ(study.log.motion->motion->t, motion.t);
  // The prediction's report and summary hold the gyroscope; calibrate's report.md
  // its RMS column.
  EXPECT_NE(ReadFile(cal / "prediction" / "summary.csv").find("gyroscope,"),
            std::string::npos);
  const std::string report = ReadFile(cal / "report.md");
  const std::size_t gyro = report.find("## Gyroscope");
  ASSERT_NE(gyro, std::string::npos);
  EXPECT_NE(report.find("RMS (Monte Carlo)", gyro), std::string::npos);
  EXPECT_NE(report.find("motion.csv", gyro), std::string::npos);
  // crlb and run from the folder above and after a move.
  fs::create_directories(dir.path() / "moved");
  fs::rename(cal, dir.path() / "moved" / "cal");
  const MpcalOutcome crlb =
      RunMpcalBinary({"crlb", "moved/cal/design.yaml", "--out", "bound"}, dir.path());
  ASSERT_EQ(crlb.status, 0) << crlb.error;
  const std::string crlb_csv = ReadFile(dir.path() / "bound" / "crlb.csv");
  EXPECT_NE(crlb_csv.find("gyroscope,"), std::string::npos) << crlb_csv;
  const MpcalOutcome run = RunMpcalBinary(
      {"run", "moved/cal/design.yaml", "--trials", "3", "--out", "again"}, dir.path());
  ASSERT_EQ(run.status, 0) << run.error;
  EXPECT_NE(ReadFile(dir.path() / "again" / "summary.csv").find("gyroscope,"),
            std::string::npos);
  // A motion.csv broken since is refused naming the key, the file, line and column.
  const fs::path moved_motion = dir.path() / "moved" / "cal" / "motion.csv";
  const std::string text = ReadFile(moved_motion);
  WriteText(moved_motion, text + "1e9,0,0,nan,0,0,0\n");
  const MpcalOutcome broken =
      RunMpcalBinary({"crlb", "moved/cal/design.yaml"}, dir.path());
  EXPECT_EQ(broken.status, 2);
  for (const std::string named :
       {"log.motion", "moved/cal/motion.csv", "column f_z_mps2", "'nan'"}) {
    EXPECT_NE(broken.error.find(named), std::string::npos) << broken.error;
  }
}

// --trials 0 still writes motion.csv and design.yaml, runs no prediction, and
// removes an earlier one.
TEST(CalibrateImuPrediction, NoTrialsWritesTheDesignAndNoPrediction) {
  const TempDir dir = FreshTempDir("calibrate_imu_no_trials");
  CalibratedImu(dir.path(), "4");
  ASSERT_TRUE(fs::exists(dir.path() / "cal" / "prediction" / "summary.csv"));
  const MpcalOutcome again = RunMpcalBinary(
      {"calibrate", "imu.csv", "--sensor", "imu", "--units", "counts", "--nominal-scale",
       "300", "--gyro-nominal-scale", "100", "--trials", "0", "--out", "cal"},
      dir.path());
  ASSERT_EQ(again.status, 0) << again.error;
  EXPECT_NE(again.error.find("removed the earlier prediction"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "cal" / "prediction"));
  EXPECT_TRUE(fs::exists(dir.path() / "cal" / "motion.csv"));
  EXPECT_EQ(ReadFile(dir.path() / "cal" / "report.md").find("RMS (Monte Carlo)"),
            std::string::npos);
}

// The prediction fits as the calibration did: the bias at every rest (the default
// --gyro-bias all-rests), and without the motions it left out at a full scale the
// handheld moves reach (motions.csv's left_out rows, numbered as
// log.motions_left_out numbers them). With --gyro-bias initial-rest the study
// observes the bias at the first rest, and report.md says so.
TEST(CalibrateImuPrediction, TheStudyFitsAsTheCalibrationDid) {
  const TempDir dir = FreshTempDir("calibrate_imu_prediction_fit");
  CalibratedImu(dir.path(), "0", {"--gyro-full-scale-dps", "100"});
  const fs::path cal = dir.path() / "cal";
  std::vector<int> left_out;
  const std::string motions = ReadFile(cal / "motions.csv");
  std::istringstream lines(motions);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("motion,", 0) == 0) continue;
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 6u) << line;
    if (f[5] == "true") left_out.push_back(std::stoi(f[0]));
  }
  ASSERT_FALSE(left_out.empty()) << motions;
  const StudyConfig study = LoadStudyConfig((cal / "design.yaml").string());
  EXPECT_EQ(study.log.motions_left_out, left_out);
  EXPECT_EQ(study.sensors[1].integration_bias, estimators::GyroBiasSource::kAllRests);
  const MpcalOutcome crlb =
      RunMpcalBinary({"crlb", "cal/design.yaml", "--out", "bound"}, dir.path());
  ASSERT_EQ(crlb.status, 0) << crlb.error;

  const TempDir fixed = FreshTempDir("calibrate_imu_prediction_fixed_bias");
  CalibratedImu(fixed.path(), "2", {"--gyro-bias", "initial-rest"});
  const StudyConfig first =
      LoadStudyConfig((fixed.path() / "cal" / "design.yaml").string());
  EXPECT_EQ(first.sensors[1].integration_bias,
            estimators::GyroBiasSource::kInitialRestObserved);
  EXPECT_TRUE(first.log.motions_left_out.empty());
  const std::string report = ReadFile(fixed.path() / "cal" / "report.md");
  EXPECT_NE(report.find("observes the bias at the first rest"), std::string::npos)
      << report;
}

}  // namespace
}  // namespace mpcal::experiments::testing
