// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/monte_carlo_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/studies/point_runner.h"
#include "experiments/studies/run_study.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

const std::string kStudy =
    Concat({Table1Header("determinism", 1000, 5), kAccelerometerYaml, kGyroscopeYaml});

RunStudyOutcome RunInto(const StudyConfig& config, const std::filesystem::path& dir,
                        int threads, std::int64_t block_size = 64) {
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.block_size = block_size;
  options.command_line = "test";
  return RunStudy(config, options).outcome;
}

// The summary is a pure function of the study: the same bytes for 1 and 2 threads
// (blocks reduced in trial order and merged in block order), and trials.csv too.
TEST(RunStudy, SummaryIsByteIdenticalForOneAndTwoThreads) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"write_trials=true"});
  const auto one = FreshTempDir("test_one"), two = FreshTempDir("test_two");
  RunInto(config, one, 1);
  RunInto(config, two, 2);
  const std::string summary = ReadFile(one / "summary.csv");
  ASSERT_GT(summary.size(), 1000u);
  EXPECT_EQ(summary, ReadFile(two / "summary.csv"));
  EXPECT_EQ(ReadFile(one / "trials.csv"), ReadFile(two / "trials.csv"));
  EXPECT_TRUE(std::filesystem::exists(one / "manifest.json"));
  EXPECT_EQ(ReadFile(one / "report.md").find("fit needs at least"), std::string::npos);
}

// abs_error_max is the worst |xi_hat - xi| of the converged fits, recounted from
// every fit the engine made (its records, full precision): the same double, so the
// same text, in each sensor's row of each parameter.
TEST(RunStudy, TheWorstErrorIsTheRecountOfEveryFit) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=300"});
  const auto dir = FreshTempDir("test_worst_error");
  RunInto(config, dir, 2);
  const StudyBlocks blocks = MakeStudyBlocks(StudyPoints(config), 64);
  std::vector<std::vector<double>> worst(2, std::vector<double>(9, 0.0));
  PlanPoint point = blocks.plan[0];
  point.keep_trials = true;
  for (std::int64_t b = 0; b < blocks.schedule.num_blocks(); ++b) {
    const BlockSchedule::Block block = blocks.schedule.at(b);
    for (const TrialRecord& t : RunBlock(point, block.begin, block.end).records) {
      if (t.status != estimators::Status::kConverged) continue;
      const auto s = static_cast<std::size_t>(t.sensor);
      const estimators::ParamVector truth = config.sensors[s].truth.xi();
      for (int j = 0; j < estimators::kNumParams; ++j) {
        worst[s][static_cast<std::size_t>(j)] =
            std::max(worst[s][static_cast<std::size_t>(j)], std::abs(t.xi[j] - truth[j]));
      }
    }
  }
  const std::vector<std::string> lines = Lines(ReadFile(dir / "summary.csv"));
  ASSERT_EQ(lines.size(), 19u);
  EXPECT_EQ(CsvCells(lines[0]).back(), "abs_error_max");
  for (std::size_t s = 0; s < 2; ++s) {
    for (int j = 0; j < estimators::kNumParams; ++j) {
      const double f = LabelOf(config.sensors[s].kind, j).si_to_display;
      EXPECT_EQ(CsvCells(lines[1 + 9 * s + static_cast<std::size_t>(j)]).back(),
                FormatNumber(worst[s][static_cast<std::size_t>(j)] * f))
          << "sensor " << s << ", parameter " << j;
    }
  }
}

// The gyroscope by integration through the engine (turntable_or_not.yaml, made small
// for the sanitizer suite): the same bytes for 1 and 2 threads (blocks of 4: several
// per run), twelve rows of
// the gyroscope (the paper's nine and frame_rotation x y z, each with its bound), no
// NaN. Its Monte Carlo against the bound is integration_trial_test.
TEST(RunStudy, IntegrationStudyIsByteIdenticalAndReportsTheFrameRotation) {
  const StudyConfig config = LoadStudyConfig(
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/turntable_or_not.yaml",
      {"trials=12", "positions=fibonacci:12", "samples_per_position=300",
       "log.initial_static_s=5"});
  const auto one = FreshTempDir("test_integration_one");
  const auto two = FreshTempDir("test_integration_two");
  EXPECT_EQ(RunInto(config, one, 1, 4).trials_done, 12);
  RunInto(config, two, 2, 4);
  const std::string summary = ReadFile(one / "summary.csv");
  EXPECT_EQ(summary, ReadFile(two / "summary.csv"));
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  int gyroscope_rows = 0, rotation_rows = 0;
  for (const std::string& line : Lines(summary)) {
    if (line.rfind("gyroscope,", 0) != 0) continue;
    ++gyroscope_rows;
    if (line.rfind("gyroscope,frame_rotation,", 0) == 0) {
      ++rotation_rows;
      EXPECT_NE(line.find(",deg,"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(gyroscope_rows, 12);
  EXPECT_EQ(rotation_rows, 3);
  EXPECT_NE(ReadFile(one / "report.md").find("method integration"), std::string::npos);
}

TEST(RunStudy, SummaryHasOneRowPerSensorParameterAxisAndNoNaN) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=300"});
  const auto dir = FreshTempDir("test_rows");
  const RunStudyOutcome outcome = RunInto(config, dir, 2);
  EXPECT_EQ(outcome.trials_done, 300);
  EXPECT_EQ(outcome.failed_fits, 0);
  const std::string summary = ReadFile(dir / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 1 + 18);
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  EXPECT_EQ(summary.find("inf"), std::string::npos);
  EXPECT_NE(summary.find("gyroscope,nonorthogonality,zx,0.02,deg,300,0,"),
            std::string::npos);
}

// weighting: full under results/convergence_drift's drift at 20000 samples: each
// RMS sits on the full-noise bound. M = 1000 trials: RMS / bound has a relative
// standard error of 1 / sqrt(2M) = 2.2 % for an efficient estimator; k = 5 of it.
// The white bound is far below (the drift dominates): the two columns differ.
TEST(RunStudy, FullWeightUnderDriftSitsOnTheFullNoiseBound) {
  const StudyConfig config =
      ParseStudyConfig(kStudy, "<test>",
                       {"samples_per_position=20000", "transition_s=10",
                        "accelerometer.noise.bias_instability_mg=0.2",
                        "accelerometer.noise.bias_instability_tau_s=100",
                        "accelerometer.noise.random_walk_mg_per_sqrt_s=0.02",
                        "gyroscope.noise.bias_instability_dps=0.015",
                        "gyroscope.noise.bias_instability_tau_s=100",
                        "gyroscope.noise.random_walk_dps_per_sqrt_s=0.002",
                        "accelerometer.weighting=full", "gyroscope.weighting=full"});
  const auto dir = FreshTempDir("test_full_weight");
  RunInto(config, dir, 2);
  const std::vector<std::string> lines = Lines(ReadFile(dir / "summary.csv"));
  ASSERT_EQ(lines.size(), 19u);
  const std::vector<std::string> header = CsvCells(lines[0]);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                    header.begin());
  };
  const std::size_t white = column("crlb_std"), full = column("crlb_full_noise_std"),
                    ratio = column("rms_to_crlb_full_noise");
  ASSERT_LT(ratio, header.size());
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> cells = CsvCells(lines[k]);
    EXPECT_NEAR(std::stod(cells[ratio]), 1.0, 5.0 / std::sqrt(2.0 * 1000)) << lines[k];
    EXPECT_GT(std::stod(cells[full]), 1.5 * std::stod(cells[white])) << lines[k];
  }
}

// MPM needs more positions than its nine parameters: with nine, every fit fails as
// invalid input, and the summary reports the failures with empty statistics.
TEST(RunStudy, FailedFitsAreCountedAndLeaveEmptyCells) {
  const StudyConfig config =
      ParseStudyConfig(kStudy, "<test>", {"trials=50", "positions=fibonacci:9"});
  const auto dir = FreshTempDir("test_fail");
  const RunStudyOutcome outcome = RunInto(config, dir, 2);
  EXPECT_EQ(outcome.total_fits, 100);
  EXPECT_EQ(outcome.failed_fits, 100);
  const std::string summary = ReadFile(dir / "summary.csv");
  EXPECT_NE(summary.find("accelerometer,scale_factor,x,0.0005,1,0,50,,,,,,,,"),
            std::string::npos)
      << summary;
  EXPECT_TRUE(outcome.failure_threshold_exceeded);
  const std::string report = ReadFile(dir / "report.md");
  EXPECT_NE(report.find("invalid_input 50"), std::string::npos);
  EXPECT_NE(report.find("The mpm fit needs at least 10 positions (its 9 parameters and "
                        "one more for its sigma0); this design has 9, so every fit is "
                        "invalid_input."),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("The mmpm fit needs at least 10 positions"), std::string::npos);
  EXPECT_NE(report.find("**Warning: 50 of 50 fits failed"), std::string::npos) << report;
}

// The threshold is a key: at max_failure_fraction = 1 the same failures are only
// counted, not flagged.
TEST(RunStudy, FailureThresholdIsAKey) {
  const StudyConfig config = ParseStudyConfig(
      kStudy, "<test>", {"trials=20", "positions=fibonacci:9", "max_failure_fraction=1"});
  const auto dir = FreshTempDir("test_threshold");
  const RunStudyOutcome outcome = RunInto(config, dir, 1);
  EXPECT_EQ(outcome.failed_fits, 40);
  EXPECT_FALSE(outcome.failure_threshold_exceeded);
  EXPECT_EQ(ReadFile(dir / "report.md").find("Warning"), std::string::npos);
}

// The six faces cannot determine the angles of MPM or MMPM: the study is refused
// before its first trial (no file written), naming each sensor and the parameters.
TEST(RunStudy, AnUnidentifiableDesignIsRefusedBeforeTheFirstTrial) {
  const StudyConfig config =
      ParseStudyConfig(kStudy, "<test>", {"trials=20", "positions=six"});
  const auto dir = FreshTempDir("test_unidentifiable");
  try {
    RunInto(config, dir, 1);
    FAIL() << "the six faces ran for MPM";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("accelerometer (mpm): theta_yz theta_zy theta_zx"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("gyroscope (mmpm): theta_yz theta_zy theta_zx"),
              std::string::npos)
        << what;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir / "manifest.json"));
}

// Allowed explicitly, it runs, and every row of both sensors' tables is marked, the
// unobservable parameters' bound said to be so.
TEST(RunStudy, AnAllowedUnidentifiableDesignMarksEveryRow) {
  const StudyConfig config = ParseStudyConfig(
      kStudy, "<test>", {"trials=20", "positions=six", "allow_unidentifiable=true"});
  const auto dir = FreshTempDir("test_allowed");
  EXPECT_EQ(RunInto(config, dir, 1).trials_done, 20);
  const std::string report = ReadFile(dir / "report.md");
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto at = report.find(what); at != std::string::npos;
         at = report.find(what, at + 1)) {
      ++n;
    }
    return n;
  };
  EXPECT_EQ(count(" † |"), 18u) << report;
  EXPECT_EQ(count("| unobservable |"), 6u) << report;
  EXPECT_EQ(count("**Not identifiable**"), 2u) << report;
}

// An identifiable design's report has no mark.
TEST(RunStudy, AnIdentifiableDesignIsNotMarked) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=20"});
  const auto dir = FreshTempDir("test_identifiable");
  RunInto(config, dir, 1);
  const std::string report = ReadFile(dir / "report.md");
  EXPECT_EQ(report.find("†"), std::string::npos);
  EXPECT_EQ(report.find("Not identifiable"), std::string::npos);
}

// A stop is seen before every trial, whatever the block's size and the noise's kind:
// a block of 300 trials started with the flag set gives up before its first, leaving
// nothing of itself (the engine then drops the whole block).
TEST(RunBlock, AStopGivesUpTheBlockBeforeItsNextTrial) {
  for (const char* noise : {"noise_generation=aggregate", "noise_generation=raw"}) {
    const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=300", noise});
    const StudyBlocks blocks = MakeStudyBlocks(StudyPoints(config), 300);
    const std::atomic<bool> stop{true};
    EXPECT_THROW(RunBlock(blocks.plan[0], 0, 300, &stop), BlockAbandoned) << noise;
    const std::atomic<bool> go{false};
    EXPECT_EQ(RunBlock(blocks.plan[0], 0, 300, &go).accumulator.trials, 300) << noise;
  }
}

// A stop while block 4 is consumed: nothing after it is consumed (the worker's block in
// flight is given up or dropped), so the state ends at block 5 whatever the timing,
// and continuing from it merges the same blocks as one run: the same bits.
TEST(RunPlan, AStopInsideTheRunResumesToTheBitsOfOneRun) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=1000"});
  const StudyBlocks blocks = MakeStudyBlocks(StudyPoints(config), 64);
  const EngineResult whole = RunPlan(blocks.plan, {.block_size = 64, .threads = 2});
  ASSERT_TRUE(whole.complete);
  std::atomic<bool> stop{false};
  const EngineResult cut =
      RunPlan(blocks.plan, {.block_size = 64, .threads = 2, .stop = &stop}, {},
              [&](const BlockSchedule::Block& b, const BlockResult&, const EngineState&) {
                if (b.index == 4) stop.store(true);
              });
  EXPECT_TRUE(cut.stop_requested);
  EXPECT_FALSE(cut.complete);
  ASSERT_EQ(cut.state.next_block, 5);
  const EngineResult resumed =
      RunPlan(blocks.plan, {.block_size = 64, .threads = 2}, cut.state);
  ASSERT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.state.points, whole.state.points);
}

// Workers elsewhere that compute the blocks before `fail_at` and fail at it, as a
// rank whose block throws.
class FailingWorkers final : public RemoteWorkers<BlockResult> {
 public:
  FailingWorkers(const StudyBlocks& blocks, std::int64_t fail_at)
      : blocks_(blocks), fail_at_(fail_at) {}
  int threads() const override { return 1; }
  void Serve(BlockPort<BlockResult>& port) override {
    for (;;) {
      const std::int64_t index = port.Claim();
      if (index == BlockPort<BlockResult>::kNoMore) return;
      if (index == BlockPort<BlockResult>::kNoRoom) {
        port.Wait(std::chrono::milliseconds(1));
        continue;
      }
      if (index >= fail_at_) throw std::runtime_error("block failed elsewhere");
      const BlockSchedule::Block b = blocks_.schedule.at(index);
      port.Deliver(index, RunBlock(blocks_.plan[b.point], b.begin, b.end));
    }
  }

 private:
  const StudyBlocks& blocks_;
  std::int64_t fail_at_;
};

// A failure elsewhere at block 6 hands the failure's observer the state of the whole
// blocks merged before it (however many the consumer reached), and continuing from it
// merges the same blocks as one run: the same bits.
TEST(RunPlan, AFailureHandsOnTheStateOfTheBlocksMergedBeforeIt) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=1000"});
  const StudyBlocks blocks = MakeStudyBlocks(StudyPoints(config), 64);
  const EngineResult whole = RunPlan(blocks.plan, {.block_size = 64, .threads = 2});
  ASSERT_TRUE(whole.complete);
  FailingWorkers workers(blocks, 6);
  std::optional<EngineState> kept;
  EXPECT_THROW(RunPlan(blocks.plan, {.block_size = 64, .threads = 0, .remote = &workers},
                       {}, {}, [&](const EngineState& state) { kept = state; }),
               std::runtime_error);
  ASSERT_TRUE(kept.has_value());
  EXPECT_LE(kept->next_block, 6);
  const EngineResult resumed =
      RunPlan(blocks.plan, {.block_size = 64, .threads = 2}, *kept);
  ASSERT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.state.points, whole.state.points);
}

// A failure of the block observer (a write, say) may leave part of a block in the
// state: no state is handed on.
TEST(RunPlan, AFailedObserverHandsOnNoState) {
  const StudyConfig config = ParseStudyConfig(kStudy, "<test>", {"trials=1000"});
  const StudyBlocks blocks = MakeStudyBlocks(StudyPoints(config), 64);
  bool handed_on = false;
  EXPECT_THROW(
      RunPlan(
          blocks.plan, {.block_size = 64, .threads = 2}, {},
          [](const BlockSchedule::Block& b, const BlockResult&, const EngineState&) {
            if (b.index == 3) throw std::runtime_error("the disk is full");
          },
          [&](const EngineState&) { handed_on = true; }),
      std::runtime_error);
  EXPECT_FALSE(handed_on);
}

}  // namespace
}  // namespace mpcal::experiments::testing
