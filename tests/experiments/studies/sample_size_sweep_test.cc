// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/sample_size_sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

const std::string kSweep = Concat({R"(
study: sample_size_sweep
name: sweep
trials: 400
seed: 5
noise_generation: aggregate
positions: cube26
samples_per_position: [100, 1000, 10000]
trials_at_samples_per_position: [1000]
sample_rate_hz: 819.2
)",
                                   kAccelerometerYaml});

TEST(SampleSizeSweep, ListsAndDefaultsParse) {
  const StudyConfig c = ParseStudyConfig(kSweep, "<test>");
  const auto& sweep = c.As<SampleSizeSweepStudy>();
  EXPECT_EQ(sweep.samples_per_position, (std::vector<int>{100, 1000, 10000}));
  EXPECT_EQ(sweep.trials_at_samples_per_position, (std::vector<int>{1000}));
  EXPECT_EQ(c.samples_per_position, 100);
  std::string no_grid = kSweep;  // the grid key commented out: the default grid
  no_grid.insert(no_grid.find("samples_per_position: ["), 1, '#');
  const StudyConfig d =
      ParseStudyConfig(no_grid, "<test>", {"trials_at_samples_per_position=[500]"});
  const std::vector<int>& grid = d.As<SampleSizeSweepStudy>().samples_per_position;
  EXPECT_EQ(grid.front(), 16);
  EXPECT_NE(std::find(grid.begin(), grid.end(), 4100), grid.end());
}

TEST(SampleSizeSweep, BadListsNameTheKey) {
  for (const char* bad : {"samples_per_position=[100, 100]", "samples_per_position=[]",
                          "trials_at_samples_per_position=[123]"}) {
    try {
      ParseStudyConfig(kSweep, "<test>", {bad});
      FAIL() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("samples_per_position"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(ParseStudyConfig(kSweep, "<test>", {"study=monte_carlo"}), ConfigError);
}

// White noise: the RMS error is sigma_theta / sqrt(N) up to O(sigma^2) terms, so
// the slope over N = 100 .. 10000 is -0.5 within its own 95 % interval (widened to
// k = 4.5 standard errors, i.e. x 4.5/1.96, so that a correct slope fails with
// probability ~7e-6 per row, 9 rows).
TEST(SampleSizeSweep, SlopesFollowTheInverseSquareRootLaw) {
  const StudyConfig config = ParseStudyConfig(kSweep, "<test>");
  const auto dir = FreshTempDir("sweep");
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = 2;
  options.command_line = "test";
  const RunStudyOutcome outcome = RunStudy(config, options).outcome;
  EXPECT_EQ(outcome.trials_done, 3 * 400);
  const auto slopes = Lines(ReadFile(dir / "slopes.csv"));
  ASSERT_EQ(slopes.size(), 1u + 9u);
  for (std::size_t k = 1; k < slopes.size(); ++k) {
    std::vector<double> v;
    std::istringstream row(slopes[k]);
    std::string field;
    for (int i = 0; std::getline(row, field, ','); ++i) {
      if (i >= 4) v.push_back(std::stod(field));
    }
    // slope, low, high, crlb_slope, crlb_full_noise_slope
    ASSERT_EQ(v.size(), 5u) << slopes[k];
    const double half = (v[2] - v[1]) / 2 * (4.5 / 1.959963984540054);
    EXPECT_NEAR(v[0], -0.5, half) << slopes[k];
    EXPECT_NEAR(v[3], -0.5, 1e-9) << slopes[k];  // the bound is exactly sigma/sqrt(N)
    EXPECT_EQ(v[4], v[3]) << slopes[k];  // white noise: the full-noise bound is it
  }
  const auto summary = Lines(ReadFile(dir / "summary.csv"));
  EXPECT_EQ(summary.size(), 1u + 3u * 9u);
  EXPECT_EQ(summary[0].rfind("samples_per_position,sensor,", 0), 0u);
  const auto trials = Lines(ReadFile(dir / "trials.csv"));
  EXPECT_EQ(trials.size(), 1u + 400u);
  EXPECT_EQ(trials[1].rfind("1000,0,accelerometer,converged,", 0), 0u) << trials[1];
}

}  // namespace
}  // namespace mpcal::experiments::testing
