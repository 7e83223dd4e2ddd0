// SPDX-License-Identifier: BSD-3-Clause
// `mpcal crlb`: the bound and the design scores of a study, without trials.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/design/design_scores.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"
#include "experiments/studies/study_bound.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kStudy =
    Concat({Table1Header("crlb", 1, 1), kAccelerometerYaml, kGyroscopeYaml});

// criteria.csv holds what ScoreDesign gives for each sensor's design, every digit
// (nine), and the printed table shows it to four (number_format.h).
TEST(CrlbCommand, WritesTheBoundAndTheDesignScores) {
  const StudyConfig c = ParseStudyConfig(kStudy, "crlb.yaml");
  const TempDir dir = FreshTempDir("crlb_scores");
  const std::string table = WriteStudyBound(c, dir);
  EXPECT_EQ(Lines(ReadFile(dir / "crlb.csv")).size(), 1u + 18u);
  const auto criteria = Lines(ReadFile(dir / "criteria.csv"));
  ASSERT_EQ(criteria.size(), 3u);
  for (std::size_t k = 0; k < c.sensors.size(); ++k) {
    const estimators::DesignScores scores = estimators::ScoreDesign(
        c.sensors[k].method, c.sensors[k].truth, SensorDesign(c, c.sensors[k]));
    ASSERT_TRUE(scores.criteria.has_value());
    const std::string expected =
        "cube26,26,4100," + std::string(k == 0 ? "accelerometer,mpm" : "gyroscope,mmpm") +
        ",9,," + FormatNumber(scores.criteria->d) + "," +
        FormatNumber(scores.criteria->a) + "," + FormatNumber(scores.criteria->e) + "," +
        FormatNumber(scores.criteria->condition_number);
    EXPECT_EQ(criteria[k + 1], expected);
    EXPECT_NE(table.find(" " + ReadableNumber(scores.criteria->a) + " "),
              std::string::npos)
        << table;
  }
  // A bias is an offset of any size: its rows give the bound, no relative one (2 mg
  // and 0.05 deg/s true: 4 digits of each, number_format.h).
  int biases = 0;
  for (const std::string& line : Lines(table)) {
    if (line.find(" bias ") == std::string::npos) continue;
    ++biases;
    EXPECT_NE(line.find(" – "), std::string::npos) << line;
    EXPECT_TRUE(line.find(" 2 ") != std::string::npos ||
                line.find(" 0.05 ") != std::string::npos)
        << line;
  }
  EXPECT_EQ(biases, 6);
}

// positions.csv lists the mounts in the order visited, in the format `positions:`
// reads: a study of that file has the same bound under drift, where the order
// matters, to the digits of the file (9 significant digits of each component move
// a bound by ~1e-9 of itself; 1e-7 is wide); the file reversed has another.
TEST(CrlbCommand, WritesThePositionsInTheOrderVisited) {
  const std::vector<std::string> drift = {
      "transition_s=10", "accelerometer.noise.random_walk_mg_per_sqrt_s=0.02",
      "gyroscope.noise.random_walk_dps_per_sqrt_s=0.002"};
  const StudyConfig c = ParseStudyConfig(kStudy, "crlb.yaml", drift);
  const TempDir dir = FreshTempDir("crlb_positions");
  WriteStudyBound(c, dir);
  const std::vector<std::string> lines = Lines(ReadFile(dir / "positions.csv"));
  ASSERT_EQ(lines.size(), 2u + 26u);
  EXPECT_EQ(lines[1], "x,y,z");
  EXPECT_EQ(lines[2], "1,0,0");  // cube26 begins with +x
  std::vector<std::string> with_file = drift;
  with_file.push_back("positions=" + (dir / "positions.csv").string());
  const StudyConfig again = ParseStudyConfig(kStudy, "crlb.yaml", with_file);
  const SensorBounds a = SensorBoundsOf(c, c.sensors[0]);
  const SensorBounds b = SensorBoundsOf(again, again.sensors[0]);
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_NEAR(b.full_noise.std[j], a.full_noise.std[j], 1e-7 * a.full_noise.std[j]);
  }
  std::string reversed = lines[0] + "\n" + lines[1] + "\n";
  for (std::size_t k = lines.size() - 1; k >= 2; --k) reversed += lines[k] + "\n";
  const fs::path reversed_path = dir / "reversed.csv";
  std::ofstream(reversed_path) << reversed;
  with_file.back() = "positions=" + reversed_path.string();
  const StudyConfig backwards = ParseStudyConfig(kStudy, "crlb.yaml", with_file);
  const SensorBounds r = SensorBoundsOf(backwards, backwards.sensors[0]);
  EXPECT_GT((r.full_noise.std - a.full_noise.std).cwiseAbs().maxCoeff(),
            1e-3 * a.full_noise.std.minCoeff());
}

// A design that cannot see every parameter: a clear row with the unobservable
// parameters named, empty criteria, no NaN.
TEST(CrlbCommand, ReportsTheUnobservable) {
  const StudyConfig c = ParseStudyConfig(kStudy, "crlb.yaml", {"positions=corners8"});
  const TempDir dir = FreshTempDir("crlb_unobservable");
  const std::string table = WriteStudyBound(c, dir);
  const std::string criteria = ReadFile(dir / "criteria.csv");
  EXPECT_NE(criteria.find("corners8,8,4100,accelerometer,mpm,7,sf_x;sf_y;sf_z;theta_yz;"
                          "theta_zy;theta_zx,,,,"),
            std::string::npos)
      << criteria;
  EXPECT_NE(table.find("not identifiable; unobservable: sf_x sf_y sf_z"),
            std::string::npos)
      << table;
  EXPECT_EQ(table.find("nan"), std::string::npos);
  EXPECT_EQ(ReadFile(dir / "crlb.csv").find("nan"), std::string::npos);
}

// Turning both ways visits every direction of cube26 twice over (-u is in the set,
// and each visit's information depends on its direction only), so the information
// doubles exactly and every bound falls by sqrt(2); rounding of the eigen-solve: 1e-12.
TEST(CrlbCommand, BothDirectionsDoubleTheVisits) {
  const StudyConfig one = ParseStudyConfig(kStudy, "crlb.yaml");
  const StudyConfig both =
      ParseStudyConfig(kStudy, "crlb.yaml", {"gyroscope.rig.both_directions=true"});
  const estimators::Crlb a = SensorCrlb(one, one.sensors[1]);
  const estimators::Crlb b = SensorCrlb(both, both.sensors[1]);
  EXPECT_EQ(SensorDesign(both, both.sensors[1]).directions.size(), 52u);
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_NEAR(b.std[j] * std::sqrt(2.0), a.std[j], 1e-12 * a.std[j]) << j;
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
