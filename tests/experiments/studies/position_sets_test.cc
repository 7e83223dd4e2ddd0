// SPDX-License-Identifier: BSD-3-Clause
// The position_sets study end to end on small inputs.
#include "experiments/studies/position_sets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "sim/position_set.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kStudy = Concat({R"(
study: position_sets
name: sets
trials: 300
seed: 5
noise_generation: aggregate
positions: [cube26, cube14, corners8]
samples_per_position: 4100
sample_rate_hz: 819.2
)",
                                   kAccelerometerYaml});

TEST(PositionSets, ParsesListsAndEqualTime) {
  const StudyConfig c = ParseStudyConfig(kStudy, "<test>", {"total_samples=106600"});
  const auto& study = c.As<PositionSetsStudy>();
  ASSERT_EQ(study.sets.size(), 3u);
  EXPECT_EQ(study.sets[1].directions.size(), 14u);
  EXPECT_EQ(*study.total_samples, 106600);
  EXPECT_EQ(c.positions.name, "cube26");  // the design point is the first set
  EXPECT_THROW(ParseStudyConfig(kStudy, "<test>", {"positions=[[1, 0, 0]]"}),
               ConfigError);
  EXPECT_THROW(ParseStudyConfig(kStudy, "<test>", {"study=monte_carlo"}), ConfigError);
}

// corners8 cannot separate the scale factors: without allow_unidentifiable the study
// is refused before its first trial, naming the set and the parameters, and writes
// nothing.
TEST(PositionSets, RefusesAnUnidentifiableSetUnlessAllowed) {
  const StudyConfig c = ParseStudyConfig(kStudy, "<test>", {});
  const TempDir dir = FreshTempDir("ps_refused");
  RunStudyOptions options;
  options.out_dir = dir;
  options.command_line = "test";
  try {
    RunStudy(c, options);
    FAIL() << "corners8 ran";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("accelerometer (mpm) at corners8: sf_x sf_y sf_z theta_yz "
                        "theta_zy theta_zx"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("cube14"), std::string::npos) << what;
    EXPECT_NE(what.find("allow_unidentifiable: true"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
}

// Equal total time: cube14 gets 106600 / 14 = 7614 samples per position; corners8,
// which cannot separate the scale factors, is run as allowed, reported as such, and
// all its fits fail (MPM needs more than 9 positions) without a NaN anywhere.
TEST(PositionSets, RunsEverySetAndReportsTheUnobservable) {
  const StudyConfig c = ParseStudyConfig(
      kStudy, "<test>", {"total_samples=106600", "allow_unidentifiable=true"});
  const TempDir dir = FreshTempDir("ps_run");
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.command_line = "test";
  const RunStudyOutcome outcome = RunStudy(c, options).outcome;
  EXPECT_EQ(outcome.trials_done, 900);
  EXPECT_EQ(outcome.failed_fits, 300);
  const std::string criteria = ReadFile(dir / "criteria.csv");
  EXPECT_NE(criteria.find("cube14,14,7614,accelerometer,mpm,9,,"), std::string::npos)
      << criteria;
  EXPECT_NE(criteria.find("corners8,8,13325,accelerometer,mpm,7,sf_x;sf_y;sf_z;theta_yz;"
                          "theta_zy;theta_zx,,,,"),
            std::string::npos)
      << criteria;
  const std::string summary = ReadFile(dir / "summary.csv");
  EXPECT_EQ(summary.rfind("position_set,sensor,", 0), 0u);
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "report.md").find("sf_x sf_y sf_z"), std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments::testing
