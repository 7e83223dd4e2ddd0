// SPDX-License-Identifier: BSD-3-Clause
// The gyroscope by known angles through the study path: turntable_or_not.yaml made a
// six-face session with a full turn about each fixture axis (the overrides of
// scripts/mpcal_results/equal_time.py, made small), its setups, blocks and outputs.
// Its Monte Carlo against the bound is known_angle_trial_test.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/studies/run_study.h"
#include "experiments/studies/sensor_setup.h"
#include "experiments/studies/study_bound.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

StudyConfig SixFaceSession(std::vector<std::string> more) {
  std::vector<std::string> overrides = {"gyroscope.method=known_angle",
                                        "accelerometer.method=mspm",
                                        "positions=six",
                                        "samples_per_position=200",
                                        "log.initial_static_s=5",
                                        "log.known_angle_turn_deg=360"};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return LoadStudyConfig(
      std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/turntable_or_not.yaml",
      overrides);
}

// The paper's nine of the gyroscope's fits of `trials` trials of the study, through
// its setups and the engine's blocks (trials.csv's records).
std::vector<estimators::ParamVector> GyroscopeFits(const StudyConfig& config,
                                                   std::int64_t trials) {
  PlanPoint point{MakeSensorSetups(config), config.seed, trials, true, nullptr};
  std::vector<estimators::ParamVector> fits;
  for (const TrialRecord& r : RunBlock(point, 0, trials).records) {
    if (r.sensor != 1) continue;
    EXPECT_EQ(r.status, estimators::Status::kConverged);
    fits.push_back(r.xi);
  }
  return fits;
}

// Noise-free (a white sigma of 1e-9 deg/s, which the fit weighs by: its error is
// ~1e-11 rad/s x 0.2 s / 2 pi < 1e-12): the trapezoid's discretisation error alone,
// an error dA of A's entries of the turn's relative error; SF_c = A_cc - 1 takes one,
// th = A_yx + A_xy two (the LQ split at small angles). Without jitter the samples
// are uniform and the turn's rate has zero first and second derivatives at both
// ends, so Euler-Maclaurin leaves the h^4 term, at most h^4 / 720 times the jump of
// w''' = theta s''''/D^4 at each end (s'''' = +-840 there, (S7)): dA <= 2.3 (h /
// D)^4 = 9e-11 at 100 Hz and D = 4 s; the parameters within 1e-9. With +-10 %
// jitter, (E) of segment_integral.h: dA <= 52.5 h_max^2 / (12 D^2) = 3.9e-5 for
// h_max = 1.2 h; the parameters within 2 dA = 7.9e-5. The guard: the truth is far
// from the ideal sensor.
TEST(KnownAngleStudy, RecoversTheTruthWithoutNoise) {
  for (const double jitter : {0.0, 0.1}) {
    SCOPED_TRACE("jitter " + std::to_string(jitter));
    const StudyConfig config =
        SixFaceSession({"gyroscope.noise.white_sigma_dps=1e-9",
                        "log.timestamp_jitter=" + std::to_string(jitter)});
    const estimators::ParamVector truth = config.sensors[1].truth.xi();
    ASSERT_GT(truth.cwiseAbs().minCoeff(), 3e-4);
    const double tolerance = jitter == 0.0 ? 1e-9 : 7.9e-5;
    for (const estimators::ParamVector& xi : GyroscopeFits(config, 2)) {
      EXPECT_LT((xi - truth).cwiseAbs().maxCoeff(), tolerance) << xi.transpose();
    }
  }
}

// The bound rows: twelve of the gyroscope (the nine and frame_rotation x y z), each
// finite and > 0, the bias's the rests' sigma / sqrt(sum N_k) (one turn per axis:
// the turns' rows are fitted exactly), 9 rests of 200 after a first stretch of 500.
TEST(KnownAngleStudy, TheBoundIsThatOfTheSessionsRestsAndTurns) {
  const StudyConfig config = SixFaceSession({});
  const SensorBounds bounds = SensorBoundsOf(config, config.sensors[1]);
  ASSERT_TRUE(bounds.frame_rotation_std);
  EXPECT_TRUE((bounds.frame_rotation_std->array() > 0.0).all());
  EXPECT_TRUE((bounds.white.std.array() > 0.0).all());
  const double sigma = config.sensors[1].noise.white_sigma;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(bounds.white.std[estimators::kBiasX + a], sigma / std::sqrt(2300.0),
                1e-9 * sigma);
  }
  EXPECT_EQ(bounds.full_noise.covariance, bounds.white.covariance);
}

RunStudyOutcome RunInto(const StudyConfig& config, const std::filesystem::path& dir,
                        int threads) {
  RunStudyOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.block_size = 4;
  options.command_line = "test";
  return RunStudy(config, options).outcome;
}

// Through RunStudy: the same bytes for 1 and 2 threads (blocks of 4: several per
// run), twelve rows of the gyroscope with their bounds, no NaN, the method named and
// no note of the norm method's least positions (six faces are not too few here).
TEST(KnownAngleStudy, IsByteIdenticalAndReportsTheFrameRotation) {
  const StudyConfig config = SixFaceSession({"trials=12"});
  const auto one = FreshTempDir("test_known_angle_one");
  const auto two = FreshTempDir("test_known_angle_two");
  EXPECT_EQ(RunInto(config, one, 1).trials_done, 12);
  RunInto(config, two, 2);
  const std::string summary = ReadFile(one / "summary.csv");
  EXPECT_EQ(summary, ReadFile(two / "summary.csv"));
  EXPECT_EQ(summary.find("nan"), std::string::npos);
  int gyroscope_rows = 0, rotation_rows = 0;
  for (const std::string& line : Lines(summary)) {
    if (line.rfind("gyroscope,", 0) != 0) continue;
    ++gyroscope_rows;
    if (line.rfind("gyroscope,frame_rotation,", 0) == 0) ++rotation_rows;
  }
  EXPECT_EQ(gyroscope_rows, 12);
  EXPECT_EQ(rotation_rows, 3);
  const std::string report = ReadFile(one / "report.md");
  EXPECT_NE(report.find("method known_angle"), std::string::npos);
  EXPECT_EQ(report.find("fit needs at least"), std::string::npos);
}

// crlb.csv (what `mpcal crlb` writes): the gyroscope's nine and its frame rotation,
// each with a bound.
TEST(KnownAngleStudy, TheCrlbTableHasTheFrameRotation) {
  int gyroscope_rows = 0, rotation_rows = 0;
  for (const std::string& line : Lines(StudyCrlbCsv(SixFaceSession({})))) {
    if (line.rfind("gyroscope,", 0) != 0) continue;
    ++gyroscope_rows;
    if (line.rfind("gyroscope,frame_rotation,", 0) == 0) ++rotation_rows;
  }
  EXPECT_EQ(gyroscope_rows, 12);
  EXPECT_EQ(rotation_rows, 3);
}

}  // namespace
}  // namespace mpcal::experiments::testing
