// SPDX-License-Identifier: BSD-3-Clause
// `mpcal crlb`: the bound and the design scores of a study, without trials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/design/design_scores.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/summary.h"
#include "experiments/studies/run_study.h"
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
    EXPECT_NE(table.find(Concat({" ", ReadableNumber(scores.criteria->a), " "})),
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

// Every study kind gives the bound at every point `mpcal run` runs, in one long
// crlb.csv led by summary.csv's columns: each point's rows are the bound of that
// point's own study (StudyCrlbRows of its config, to the byte) and the printed
// table has a row per point, sensor, parameter and axis.
TEST(CrlbCommand, GivesTheBoundAtEveryPointOfEveryKind) {
  const std::vector<std::string> kinds = EveryStudyKind("\nname: kinds\nseed: 1\n", 2);
  const std::vector<std::string> leading[] = {
      {}, {"samples_per_position"}, {"position_set"}, {"pose_error_deg", "method"}};
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    const StudyConfig c = ParseStudyConfig(
        Concat({kinds[k], "sample_rate_hz: 819.2\nnoise_generation: aggregate\n"}),
        "kinds.yaml");
    const TempDir dir = FreshTempDir("crlb_kind_" + std::to_string(k));
    const std::string table = WriteStudyBound(c, dir);
    const std::vector<StudyPoint> points = StudyPoints(c);
    const std::vector<std::string> lines = Lines(ReadFile(dir / "crlb.csv"));
    const std::size_t rows = 9 * c.sensors.size();
    ASSERT_EQ(lines.size(), 1 + points.size() * rows) << kinds[k];
    std::string header;
    for (const std::string& name : leading[k]) header.append(name).append(",");
    EXPECT_EQ(lines[0].rfind(header + "sensor,parameter,", 0), 0u) << lines[0];
    for (std::size_t p = 0; p < points.size(); ++p) {
      std::ostringstream one;
      WriteCrlbCsv(one, StudyCrlbRows(points[p].config));
      const std::vector<std::string> expected = Lines(one.str());
      std::string cells;
      for (const std::string& cell : points[p].cells) cells.append(cell).append(",");
      for (std::size_t r = 0; r < rows; ++r) {
        EXPECT_EQ(lines[1 + p * rows + r], cells + expected[1 + r]) << kinds[k];
      }
    }
    const std::vector<std::string> printed = Lines(table);
    const auto crlb_rows = static_cast<std::size_t>(
        std::count_if(printed.begin(), printed.end(), [](const std::string& line) {
          return line.find(" scale_factor ") != std::string::npos;
        }));
    EXPECT_EQ(crlb_rows, 3 * points.size() * c.sensors.size()) << table;
    EXPECT_EQ(Lines(ReadFile(dir / "criteria.csv")).size(),
              1 + points.size() * c.sensors.size());
  }
}

// A sample_size_sweep's bound falls as 1/sqrt(N) from point to point (white noise:
// the information is N times one sample's; 1e-9 is the bound's rounding).
TEST(CrlbCommand, TheSweepsBoundFollowsItsPoints) {
  const StudyConfig c =
      ParseStudyConfig(Concat({EveryStudyKind("\nname: n\nseed: 1\n", 2)[1],
                               "sample_rate_hz: 819.2\nnoise_generation: aggregate\n"}),
                       "n.yaml");
  const std::vector<BoundTable> points = StudyPointBounds(c);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[1].cells, std::vector<std::string>{"1000"});
  for (std::size_t r = 0; r < points[0].rows.size(); ++r) {
    const double at_100 = *points[0].rows[r].crlb_std;
    const double at_1000 = *points[1].rows[r].crlb_std;
    EXPECT_NEAR(at_1000 * std::sqrt(10.0), at_100, 1e-9 * at_100) << r;
  }
  EXPECT_EQ(points[1].criteria.front().samples_per_position, 1000);
}

// A parameter sweep's criteria.csv leads with the point's value (the table already
// names the set, N and method), and the sets of position_sets, whose positions
// differ, go to directions.csv led by the set.
TEST(CrlbCommand, NamesEachPointInEveryFile) {
  const std::vector<std::string> kinds = EveryStudyKind("\nname: files\nseed: 1\n", 2);
  const std::string tail = "sample_rate_hz: 819.2\nnoise_generation: aggregate\n";
  const TempDir dir = FreshTempDir("crlb_files");
  WriteStudyBound(ParseStudyConfig(Concat({kinds[3], tail}), "s.yaml"), dir / "sweep");
  const std::vector<std::string> criteria = Lines(ReadFile(dir / "sweep/criteria.csv"));
  ASSERT_EQ(criteria.size(), 5u);
  EXPECT_EQ(criteria[0].rfind("pose_error_deg,position_set,positions,", 0), 0u);
  EXPECT_EQ(criteria[3].rfind("0.1,cube26,26,4100,accelerometer,mspm,9,", 0), 0u)
      << criteria[3];
  EXPECT_EQ(criteria[4].rfind("0.1,cube26,26,4100,accelerometer,mpm,9,", 0), 0u)
      << criteria[4];
  EXPECT_FALSE(fs::exists(dir / "sweep/directions.csv"));
  WriteStudyBound(ParseStudyConfig(Concat({kinds[2], tail}), "p.yaml"), dir / "sets");
  const std::vector<std::string> directions =
      Lines(ReadFile(dir / "sets/directions.csv"));
  ASSERT_EQ(directions.size(), 1u + 26u + 14u);
  EXPECT_EQ(directions[0], "position_set,x,y,z");
  EXPECT_EQ(directions[1].rfind("cube26,", 0), 0u);
  EXPECT_EQ(directions.back().rfind("cube14,", 0), 0u);
  EXPECT_EQ(Lines(ReadFile(dir / "sets/positions.csv")).size(), 2u + 26u);
  EXPECT_EQ(ReadFile(dir / "sets/criteria.csv").find("position_set,position_set"),
            std::string::npos);
}

// position_sets at an equal total needs no samples_per_position: the design point
// is the first set at its share (106600 / 26 = 4100), and each set's bound is at
// its own share (106600 / 14 = 7614.3 -> 7614), whether total_samples is in the
// file or given by --set.
TEST(CrlbCommand, PositionSetsAtAnEqualTotalNeedNoSamplesPerPosition) {
  const std::string sets =
      Concat({"study: position_sets\nname: total\nseed: 1\n"
              "trials: 2\nsample_rate_hz: 819.2\nnoise_generation: aggregate\n"
              "positions: [cube26, cube14, fibonacci:20]\n",
              kGyroscopeYaml});
  for (const StudyConfig& c :
       {ParseStudyConfig(Concat({sets, "total_samples: 106600\n"}), "t.yaml"),
        ParseStudyConfig(sets, "t.yaml", {"total_samples=106600"})}) {
    EXPECT_EQ(c.samples_per_position, 4100);
    const std::vector<BoundTable> points = StudyPointBounds(c);
    ASSERT_EQ(points.size(), 3u);
    EXPECT_EQ(points[0].criteria.front().samples_per_position, 4100);
    EXPECT_EQ(points[1].criteria.front().samples_per_position, 7614);
    EXPECT_EQ(points[2].criteria.front().samples_per_position, 5330);
    const StudyConfig again = ParseStudyConfig(WriteStudyYaml(c), "again.yaml");
    EXPECT_EQ(again, c);
  }
  try {
    ParseStudyConfig(sets, "t.yaml");
    ADD_FAILURE() << "no samples at all was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'samples_per_position': missing"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
