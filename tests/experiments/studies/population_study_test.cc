// SPDX-License-Identifier: BSD-3-Clause
// A population of sensors ([Paper, Table 3]; experiments/configs/
// adis16354_population.yaml) through the engine: the same bytes for any thread
// count, absolute rows, quantiles of |e| against the exact order statistics of the
// same trials, the yield against a count of them, and the navigation cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/engine/population.h"
#include "experiments/output/summary.h"
#include "experiments/studies/run_study.h"
#include "experiments/studies/sensor_setup.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

StudyConfig Population(std::vector<std::string> overrides) {
  return LoadStudyConfig(
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/adis16354_population.yaml",
      overrides);
}

void RunInto(const StudyConfig& config, const std::filesystem::path& dir, int threads) {
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.block_size = 64;  // several blocks a run
  options.command_line = "test";
  RunStudy(config, options);
}

// The value of `column` in the summary row of (sensor, parameter, axis).
std::string Cell(const std::string& summary, const std::string& row_prefix,
                 const std::string& column) {
  const std::vector<std::string> lines = Lines(summary);
  const std::vector<std::string> header = CsvCells(lines.at(0));
  const auto at = std::find(header.begin(), header.end(), column) - header.begin();
  for (const std::string& line : lines) {
    if (line.rfind(row_prefix, 0) == 0)
      return CsvCells(line).at(static_cast<std::size_t>(at));
  }
  return "(no row)";
}

TEST(PopulationStudy, IsByteIdenticalForOneAndTwoThreadsWithAbsoluteRows) {
  // Two short outages: the strapdown's steps grow with the longest (sanitizer suite).
  const StudyConfig config = Population({"trials=300", "navigation.durations_s=[1, 10]"});
  const auto one = FreshTempDir("test_population_one");
  const auto two = FreshTempDir("test_population_two");
  RunInto(config, one, 1);
  RunInto(config, two, 2);
  const std::string summary = ReadFile(one / "summary.csv");
  EXPECT_EQ(summary, ReadFile(two / "summary.csv"));
  EXPECT_EQ(ReadFile(one / "navigation.csv"), ReadFile(two / "navigation.csv"));
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  EXPECT_EQ(ReadFile(one / "navigation.csv").find("nan"), std::string::npos);
  // The truth crosses zero: no relative error, no mean estimate; the RMS, its
  // interval, the quantiles and the population's bound are there.
  const std::string row = "accelerometer,bias,x,";
  EXPECT_EQ(Cell(summary, row, "relative_rms_pct"), "");
  EXPECT_EQ(Cell(summary, row, "mean_estimate"), "");
  EXPECT_NE(Cell(summary, row, "rms_ci_low"), "");
  EXPECT_NE(Cell(summary, row, "abs_error_p999"), "");
  EXPECT_NE(Cell(summary, row, "crlb_std"), "");
  EXPECT_NE(ReadFile(one / "report.md").find("A population"), std::string::npos);
}

// The engine's sketches against the sorted |e| of the same trials (records in SI,
// the truths redrawn): exact on 300 trials, within the sketch's alpha (plus the
// rounding of log: 1e-12) on 3000, past its 1024 exact values. The yield's counts
// equal a count of the same trials.
TEST(PopulationStudy, QuantilesAndYieldAgainstTheSortedTrials) {
  for (const std::int64_t trials : {300, 3000}) {
    const StudyConfig config = Population({"trials=" + std::to_string(trials)});
    PlanPoint point{MakeSensorSetups(config), config.seed, trials, true, nullptr};
    const BlockResult block = RunBlock(point, 0, trials);
    for (std::size_t s = 0; s < 2; ++s) {
      const SensorStudyConfig& sensor = config.sensors[s];
      const SensorAccumulator& acc = block.accumulator.sensors[s];
      ASSERT_EQ(acc.ok(), trials);
      for (int j = 0; j < estimators::kNumParams; ++j) {
        std::vector<double> abs_e;
        std::int64_t within = 0;
        for (const TrialRecord& r : block.records) {
          if (r.sensor != static_cast<int>(s)) continue;
          const double truth =
              DrawTruth(sensor.truth.xi(), sensor.population_sd, sensor.kind, config.seed,
                        static_cast<std::uint64_t>(r.trial))[j];
          abs_e.push_back(std::abs(r.xi[j] - truth));
          within += abs_e.back() <= *sensor.spec[static_cast<std::size_t>(j)] ? 1 : 0;
        }
        std::sort(abs_e.begin(), abs_e.end());
        EXPECT_EQ(acc.within_spec[static_cast<std::size_t>(j)], within);
        const QuantileSketch& q = acc.abs_error[static_cast<std::size_t>(j)];
        for (const int per_mille : kAbsErrorPerMille) {
          const auto k = static_cast<std::size_t>((per_mille * trials + 999) / 1000);
          const double exact = abs_e[k - 1];
          if (trials <= QuantileSketch::kExactCapacity) {
            EXPECT_EQ(*q.Quantile(per_mille, 1000), exact);
          } else {
            EXPECT_LE(std::abs(*q.Quantile(per_mille, 1000) - exact),
                      QuantileSketch::kRelativeAccuracy * (1 + 1e-12) * exact);
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
