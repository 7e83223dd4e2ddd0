// SPDX-License-Identifier: BSD-3-Clause
// A positions file with a samples column in a study: samples_per_position is then
// the count of the sets without one, and what would conflict is refused by name.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

// The study's own keys around `positions` and `samples`, each given as whole lines
// (empty: left out), then the accelerometer.
std::string Study(const std::string& kind, const std::string& positions,
                  const std::string& samples) {
  return Concat({"study: ", kind, "\nname: counts\ntrials: 10\nseed: 1\n",
                 "noise_generation: aggregate\n", positions, samples,
                 "sample_rate_hz: 819.2\n", kAccelerometerYaml});
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseStudyConfig(text, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

void ExpectHasAll(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "'" << part << "' not in the message: " << message;
  }
}

class StudyConfigCounts : public ::testing::Test {
 protected:
  StudyConfigCounts() : dir_(FreshTempDir("config_counts")) {
    std::filesystem::create_directories(dir_);
    counted_ = Write("counted.csv",
                     "# a calibration\nx,y,z,samples\n1,0,0,4100\n"
                     "0,1,0,300\n0,0,1,12\n-1,0,0,4100\n0,-1,0,7\n"
                     "0,0,-1,1\n");
    plain_ = Write("plain.csv", "x,y,z\n1,0,0\n0,1,0\n0,0,1\n-1,0,0\n0,-1,0\n0,0,-1\n");
  }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  TempDir dir_;
  std::string counted_, plain_;
};

TEST_F(StudyConfigCounts, TheFilesCountsNeedNoSamplesPerPosition) {
  const StudyConfig c =
      ParseStudyConfig(Study("monte_carlo", "positions: " + counted_ + "\n", ""), "t");
  EXPECT_EQ(c.samples_per_position, 0);
  EXPECT_EQ(c.positions.samples, (std::vector<int>{4100, 300, 12, 4100, 7, 1}));
  const auto inputs = StudyInputs(c);
  ASSERT_EQ(inputs.size(), 1u);
  EXPECT_EQ(inputs[0].first, counted_);
}

TEST_F(StudyConfigCounts, SamplesPerPositionBesidesTheFilesCountsIsRefused) {
  const std::string text =
      Study("monte_carlo", "positions: " + counted_ + "\n", "samples_per_position: 50\n");
  ExpectHasAll(ErrorOf(text),
               {"test.yaml:7: key 'samples_per_position': would be ignored: the "
                "positions file '" +
                counted_ + "' gives each position's count (column samples)"});
  // Without counts in the file it stays required, with its message.
  ExpectHasAll(ErrorOf(Study("monte_carlo", "positions: " + plain_ + "\n", "")),
               {"key 'samples_per_position': missing (required)"});
}

TEST_F(StudyConfigCounts, ASampleSizeSweepCannotTakeTheFilesCounts) {
  ExpectHasAll(
      ErrorOf(Study("sample_size_sweep", "positions: " + counted_ + "\n", "")),
      {"test.yaml:6: key 'positions': value '" + counted_ +
       "' gives each position's count (column samples), but sample_size_sweep sets "
       "every count from samples_per_position"});
}

// position_sets: a counted set keeps its counts, samples_per_position serves the
// others (and is required for them); total_samples would override the counts.
TEST_F(StudyConfigCounts, PositionSetsMixCountedAndPlainSets) {
  const std::string both = "positions: [" + counted_ + ", cube26]\n";
  const StudyConfig c =
      ParseStudyConfig(Study("position_sets", both, "samples_per_position: 64\n"), "t");
  const auto& sets = c.As<PositionSetsStudy>().sets;
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].samples.size(), 6u);
  EXPECT_TRUE(sets[1].samples.empty());
  EXPECT_EQ(c.samples_per_position, 64);
  ExpectHasAll(ErrorOf(Study("position_sets", both, "")),
               {"key 'samples_per_position': missing (required)"});
  const std::string only = "positions: [" + counted_ + ", " + counted_ + "]\n";
  EXPECT_EQ(ParseStudyConfig(Study("position_sets", only, ""), "t").samples_per_position,
            0);
  ExpectHasAll(ErrorOf(Study("position_sets", only, "samples_per_position: 64\n")),
               {"key 'samples_per_position': would be ignored: every set of positions "
                "gives each position's count"});
  ExpectHasAll(
      ErrorOf(Study("position_sets", both, "samples_per_position: 64\n") +
              "total_samples: 26000\n"),
      {"key 'total_samples': cannot be combined with a set that gives each position's "
       "count: '" +
       counted_ + "' has the column samples"});
}

TEST_F(StudyConfigCounts, ABadCountNamesTheKeyFileLineAndValue) {
  const std::string bad = Write("bad.csv", "x,y,z,samples\n1,0,0,12\n0,1,0,0\n");
  ExpectHasAll(
      ErrorOf(Study("monte_carlo", "positions: " + bad + "\n", "")),
      {"test.yaml:6: key 'positions': value '" + bad + "' is not a position set",
       "position set file '" + bad + "' line 3: samples '0' must be an integer"});
}

}  // namespace
}  // namespace mpcal::experiments::testing
