// The position_sets study, mpcal design's CSV and mpcal allan, end to end on small
// inputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/allan_command.h"
#include "experiments/design_command.h"
#include "experiments/position_sets_study.h"
#include "experiments/study_config.h"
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
  ASSERT_EQ(c.position_sets.size(), 3u);
  EXPECT_EQ(c.position_sets[1].directions.size(), 14u);
  EXPECT_EQ(*c.total_samples, 106600);
  EXPECT_THROW(ParseStudyConfig(kStudy, "<test>", {"positions=[[1, 0, 0]]"}),
               ConfigError);
  EXPECT_THROW(ParseStudyConfig(kStudy, "<test>", {"study=monte_carlo"}), ConfigError);
}

// Equal total time: cube14 gets 106600 / 14 = 7614 samples per position; corners8,
// which cannot separate the scale factors, is reported as such and all its fits fail
// (MPM needs more than 9 positions) without a NaN anywhere.
TEST(PositionSets, RunsEverySetAndReportsTheUnobservable) {
  const StudyConfig c = ParseStudyConfig(kStudy, "<test>", {"total_samples=106600"});
  const fs::path dir = FreshTempDir("ps_run");
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.command_line = "test";
  const RunStudyOutcome outcome = RunPositionSets(c, options);
  EXPECT_EQ(outcome.trials_done, 900);
  EXPECT_EQ(outcome.failed_fits, 300);
  const std::string criteria = ReadFile(dir / "criteria.csv");
  EXPECT_NE(criteria.find("cube14,14,7614,accelerometer,mpm,9,,"), std::string::npos)
      << criteria;
  EXPECT_NE(criteria.find("corners8,8,13325,accelerometer,mpm,7,sf_x;sf_y;sf_z,,,,"),
            std::string::npos)
      << criteria;
  const std::string summary = ReadFile(dir / "summary.csv");
  EXPECT_EQ(summary.rfind("position_set,sensor,", 0), 0u);
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  EXPECT_NE(ReadFile(dir / "report.md").find("sf_x sf_y sf_z"), std::string::npos);
  fs::remove_all(dir);
}

// The design is written as a positions CSV that a study reads back.
TEST(Design, WritesAPositionsCsvThatStudiesRead) {
  const fs::path dir = FreshTempDir("ps_design");
  DesignArgs args;
  args.count = 12;
  args.starts = 4;
  args.out_csv = dir / "d.csv";
  args.command_line = "test";
  const std::string text = RunDesign(args);
  EXPECT_NE(text.find("fibonacci:12"), std::string::npos) << text;
  const sim::PositionSet set = sim::MakePositionSet((dir / "d.csv").string());
  EXPECT_EQ(set.directions.size(), 12u);
  args.criterion.assign(1, 'E');  // (a literal here trips GCC 12 -Wrestrict)
  EXPECT_THROW(RunDesign(args), ConfigError);
  fs::remove_all(dir);
}

// A recorded log of white noise: the Allan deviation at m = 1 is the sample std
// (0.5 here: an exact alternating +-0.5 signal has Allan variance (1/2)<(dy)^2> =
// 0.5, deviation 0.707 at tau = 1/fs); a non-uniform time column is rejected.
TEST(Allan, ReadsARecordedLog) {
  const fs::path dir = FreshTempDir("ps_allan");
  fs::create_directories(dir);
  {
    std::ofstream out(dir / "log.csv");
    out << "time,x,y,z\n";
    for (int k = 0; k < 64; ++k) {
      const double v = (k % 2 == 0) ? 0.5 : -0.5;
      out << k * 0.01 << ',' << v << ',' << v << ',' << v << '\n';
    }
  }
  AllanArgs args;
  args.recorded_csv = dir / "log.csv";
  args.out_dir = dir;
  RunAllan(std::nullopt, args);
  const std::string csv = ReadFile(dir / "allan.csv");
  EXPECT_NE(csv.find("x,1,0.01,0.707106781"), std::string::npos) << csv;
  {
    std::ofstream out(dir / "bad.csv");
    out << "time,x,y,z\n0,1,1,1\n0.01,1,1,1\n0.05,1,1,1\n0.06,1,1,1\n";
  }
  args.recorded_csv = dir / "bad.csv";
  EXPECT_THROW(RunAllan(std::nullopt, args), ConfigError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mpcal::experiments::testing
