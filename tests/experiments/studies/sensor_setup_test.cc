// SPDX-License-Identifier: BSD-3-Clause
// The sensors of a study whose positions file gives each position's sample count:
// the generator, the design of the bound and a Monte Carlo run agree on the counts.
#include "experiments/studies/sensor_setup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "sim/rig.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

// cube26 with the faces 8000 samples each, the edges 1000 and the corners 200.
std::vector<int> Cube26Counts() {
  std::vector<int> counts(6, 8000);
  counts.insert(counts.end(), 12, 1000);
  counts.insert(counts.end(), 8, 200);
  return counts;
}

// The Table 1 sensors on cube26 with Cube26Counts, the gyroscope turning both ways:
// a study file and its positions file in `dir`.
StudyConfig CountedStudy(const fs::path& dir, std::int64_t trials) {
  fs::create_directories(dir);
  const fs::path csv = dir / "positions.csv";
  std::ofstream(csv) << sim::PositionSetCsv(sim::MakePositionSet("cube26").directions,
                                            "counted", Cube26Counts());
  const std::string study =
      Concat({"study: monte_carlo\nname: counted\ntrials: ", std::to_string(trials),
              "\nseed: 9\nnoise_generation: aggregate\npositions: ", csv.string(),
              "\nsample_rate_hz: 819.2\n", kAccelerometerYaml, kGyroscopeYaml,
              "  rig: { both_directions: true }\n"});
  return ParseStudyConfig(study, "counted.yaml");
}

// The design of each sensor has the counts of its visits (both visits of a gyro
// mount share the mount's), the generator makes the same, and the bound is that of
// the design built here by hand (the same operations: ==).
TEST(SensorSetup, TheDesignAndTheGeneratorTakeEveryVisitsCount) {
  const TempDir dir = FreshTempDir("setup_counts");
  const StudyConfig config = CountedStudy(dir, 1);
  ASSERT_EQ(config.sensors.size(), 2u);
  ASSERT_TRUE(config.sensors[1].rig.both_directions);
  const std::vector<int> counts = Cube26Counts();
  std::vector<int> twice;
  for (const int n : counts) twice.insert(twice.end(), 2, n);
  const std::vector<SensorSetup> setups = MakeSensorSetups(config);
  for (std::size_t k = 0; k < 2; ++k) {
    const SensorStudyConfig& sensor = config.sensors[k];
    const std::vector<int>& expected = k == 0 ? counts : twice;
    const estimators::Design design = SensorDesign(config, sensor);
    EXPECT_EQ(design.samples, expected) << k;
    EXPECT_EQ(setups[k].generator.sample_counts(), expected) << k;
    estimators::Design by_hand{
        sim::NominalDirections(config.positions, sensor.reference, k == 1),
        std::abs(sensor.reference), sensor.noise.white_sigma, 0};
    by_hand.samples = expected;
    EXPECT_EQ(SensorCrlb(config, sensor).std,
              estimators::ComputeCrlb(sensor.method, sensor.truth, by_hand).std)
        << k;
  }
}

// M = 2000 trials: every parameter's RMS error over the CRLB of the counted design
// within 1 +- k / sqrt(2M) (the RMS of M normal errors has relative sd 1/sqrt(2M);
// the bias and excess variance of the fits are O(s_i^2 / K^2) < 1e-5 here), k = 4.5:
// p ~ 7e-6 per check, 18 checks. Seed fixed, not tuned.
TEST(SensorSetup, AMonteCarloRunMatchesTheBoundOfTheCounts) {
  constexpr std::int64_t kTrials = 2000;
  constexpr double kK = 4.5;
  const TempDir dir = FreshTempDir("setup_counts_run");
  RunStudyOptions options;
  options.out_dir = dir / "out";
  options.threads = 2;
  options.command_line = "test";
  RunStudy(CountedStudy(dir, kTrials), options);
  const std::vector<std::string> rows = Lines(ReadFile(dir / "out" / "summary.csv"));
  ASSERT_EQ(rows.size(), 1u + 18u);
  const std::vector<std::string> header = CsvCells(rows[0]);
  ASSERT_EQ(header[5], "trials_ok");
  ASSERT_EQ(header[15], "rms_to_crlb");
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> cells = CsvCells(rows[r]);
    ASSERT_EQ(cells[5], std::to_string(kTrials)) << rows[r];
    EXPECT_NEAR(std::stod(cells[15]), 1.0, kK / std::sqrt(2.0 * kTrials)) << rows[r];
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
