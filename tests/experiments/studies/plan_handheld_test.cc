// SPDX-License-Identifier: BSD-3-Clause
// `mpcal plan --rig handheld` with a gyroscope target: the gyroscope by integration
// of a log moved by hand, on the sensors and motion of experiments/configs/log_imu.yaml.
// The plan's study is an integration study whose bound (read back from its YAML) is
// the one scored, whose Monte Carlo RMS sits on it, whose total time counts the
// initial static stretch and one move per transition; the bound falls with the dwell
// (the bisection's premise); a target out of reach is reported with the closest
// achievable; what the integration cannot take is refused naming its key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/plan_report.h"
#include "experiments/studies/study_bound.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

// log_imu.yaml's design: 100 Hz, a 45 s first rest, 2 s moves by hand with a 5 deg
// wobble and a 30 deg twist, 10 % timestamp jitter, 16-bit ADC counts.
constexpr char kHandheldHeader[] = R"(study: monte_carlo
name: handheld
trials: 40
seed: 7
noise_generation: aggregate
positions: fibonacci:36
samples_per_position: 300
sample_rate_hz: 100.0
log:
  initial_static_s: 45.0
  motion_s: 2.0
  handheld_deg: 5.0
  twist_deg: 30.0
  timestamp_jitter: 0.1
  adc_offset_counts: 32768
  accelerometer_counts_per_mps2: 300
  gyroscope_counts_per_dps: 100
)";

StudyConfig Handheld(std::string_view more = "") {
  return ParseStudyConfig(
      Concat({kHandheldHeader, kLogAccelerometerYaml, LogGyroscopeYaml("mmpm"),
              "  frame_rotation_deg: [0.5, -0.8, 0.3]\n", more}),
      "handheld plan test study");
}

PlanOptions Options(std::vector<std::string> targets) {
  PlanOptions options;
  options.rig = PlanRig::kHandheld;
  options.max_total_s = 600.0;
  options.design_starts = 2;
  for (const std::string& t : targets) options.targets.push_back(ParsePlanTarget(t));
  return options;
}

const std::vector<std::string> kTargets = {"gyroscope.scale_factor<=1500ppm",
                                           "gyroscope.bias<=0.008dps"};

TEST(HandheldPlan, IsAnIntegrationStudyWithThePrintedBoundThatItsMonteCarloMeets) {
  const Plan plan = MakePlan(Handheld(), Options(kTargets), {.trials = 40, .threads = 2});
  ASSERT_TRUE(plan.reached()) << UnreachableText(plan);
  const PlanChoice& best = plan.result.choices.front();
  EXPECT_TRUE(best.candidate.integration);
  EXPECT_EQ(ChoiceMethods(plan.base, best), "accelerometer mpm, gyroscope integration");
  const StudyConfig read_back = ParseStudyConfig(WriteStudyYaml(plan.study), "plan.yaml");
  ASSERT_EQ(read_back.sensors.size(), 2u);
  EXPECT_TRUE(read_back.sensors.back().integration);
  EXPECT_EQ(read_back.noise_generation, sim::NoiseGeneration::kRaw);
  // What `mpcal crlb plan.yaml` prints (StudyCrlbRows): the integration's and MPM's
  // bounds are their estimators' own, so its rows are those the plan scored by.
  const std::vector<CrlbRow> crlb = StudyCrlbRows(read_back);
  const std::vector<double> bounds = TargetBounds(read_back, plan.options.targets);
  for (std::size_t t = 0; t < kTargets.size(); ++t) {
    // The YAML's numbers round-trip (17 digits), the log is the seed's: the same bound
    // to the solver's rounding (1e-9 relative).
    EXPECT_NEAR(bounds[t], best.bound_si[t], 1e-9 * best.bound_si[t]) << kTargets[t];
    EXPECT_LE(bounds[t], plan.options.targets[t].limit_si) << kTargets[t];
  }
  EXPECT_FALSE(crlb.empty());
  // The least dwell: one sample fewer misses a target.
  PlanChoice shorter = best;
  ASSERT_GT(shorter.samples_per_position, 1);
  shorter.samples_per_position -= 1;
  const std::vector<double> fewer =
      TargetBounds(PlanStudy(plan.base, shorter), plan.options.targets);
  bool misses = false;
  for (std::size_t t = 0; t < fewer.size(); ++t) {
    misses = misses || fewer[t] > plan.options.targets[t].limit_si;
  }
  EXPECT_TRUE(misses);
  // 40 trials: RMS/bound has the relative standard error 1/sqrt(2 n) = 11 %; within 4
  // of it (any seed but 6e-5 of them), and the RMS within the target by as much.
  ASSERT_EQ(plan.checks.size(), kTargets.size());
  const double tolerance = 4.0 / std::sqrt(2.0 * 40.0);
  for (std::size_t t = 0; t < kTargets.size(); ++t) {
    const TargetCheck& c = plan.checks[t];
    EXPECT_EQ(c.fits, 40) << kTargets[t];
    EXPECT_NEAR(c.ratio, 1.0, tolerance) << kTargets[t];
    EXPECT_LE(c.rms_si, plan.options.targets[t].limit_si * (1.0 + tolerance))
        << kTargets[t];
  }
}

// T = S + n N / fs + (n - 1) r: the 45 s first rest, the dwells, and one move by hand
// (--transition-s, which becomes the log's motion_s; absent, the study's 2 s) per
// transition. Within 200 s, for short logs.
TEST(HandheldPlan, CountsTheFirstRestAndOneMovePerTransition) {
  PlanOptions options = Options({"gyroscope.bias<=0.01dps"});
  options.max_total_s = 200.0;
  EXPECT_EQ(PlanBaseStudy(Handheld(), options).log.motion_s, 2.0);
  options.transition_s = 3.0;
  const StudyConfig base = PlanBaseStudy(Handheld(), options);
  EXPECT_EQ(base.log.motion_s, 3.0);
  EXPECT_EQ(BetweenPositionsSeconds(base, options), 3.0);
  EXPECT_EQ(StartSeconds(base), 45.0);
  const PlanResult result =
      SearchPlan(base, PlanCandidates(base, options), options.targets, options);
  ASSERT_FALSE(result.choices.empty());
  const PlanChoice& best = result.choices.front();
  const double n = static_cast<double>(best.candidate.positions.directions.size());
  EXPECT_DOUBLE_EQ(best.total_s,
                   45.0 + n * best.samples_per_position / 100.0 + (n - 1.0) * 3.0);
}

// The bisection's premise on the plan's first candidate: no bound rises with N
// beyond the plateau's wobble (plan_search.cc: 4e-4 relative where it has levelled).
TEST(HandheldPlan, TheBoundFallsWithTheDwell) {
  const PlanOptions options = Options({"gyroscope.scale_factor<=1000ppm"});
  const StudyConfig base = PlanBaseStudy(Handheld(), options);
  const std::vector<PlanCandidate> candidates = PlanCandidates(base, options);
  ASSERT_FALSE(candidates.empty());
  const std::vector<PlanTarget> every = {
      ParsePlanTarget("gyroscope.scale_factor<=1"),
      ParsePlanTarget("gyroscope.bias<=1dps"),
      ParsePlanTarget("gyroscope.nonorthogonality<=1deg")};
  std::vector<double> before;
  for (const int n : {1, 10, 100, 1000, 3000}) {
    const PlanChoice at{.candidate = candidates.front(),
                        .samples_per_position = n,
                        .total_s = 0.0,
                        .bound_si = {}};
    const std::vector<double> bounds = TargetBounds(PlanStudy(base, at), every);
    for (std::size_t t = 0; t < before.size(); ++t) {
      EXPECT_LE(bounds[t], before[t] * (1.0 + 4e-4)) << every[t].text << " at N " << n;
    }
    before = bounds;
  }
}

// 1 ppm of scale factor: the moves carry it, and within 600 s no plan gets near.
TEST(HandheldPlan, ReportsATargetOutOfReachWithTheClosestAchievable) {
  const Plan plan =
      MakePlan(Handheld(), Options({"gyroscope.scale_factor<=1ppm"}), {.trials = 0});
  ASSERT_FALSE(plan.reached());
  ASSERT_EQ(plan.result.closest_si.size(), 1u);
  EXPECT_TRUE(std::isfinite(plan.result.closest_si[0]));
  EXPECT_GT(plan.result.closest_si[0], 1e-6);
  const std::string text = UnreachableText(plan);
  EXPECT_NE(text.find("--rig handheld within --max-total-s 600"), std::string::npos)
      << text;
  EXPECT_NE(text.find("gyroscope.scale_factor<=1ppm: not met; alone, the closest any "
                      "plan gets is "),
            std::string::npos)
      << text;
}

std::string RefusalOf(const StudyConfig& study, const PlanOptions& options) {
  try {
    PlanBaseStudy(study, options);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(HandheldPlan, RefusesWhatTheIntegrationCannotTakeNamingIt) {
  const PlanOptions options = Options({"gyroscope.bias<=0.01dps"});
  const StudyConfig gyroscope_only = ParseStudyConfig(
      Concat({kHandheldHeader, LogGyroscopeYaml("mmpm")}), "gyroscope alone");
  EXPECT_NE(RefusalOf(gyroscope_only, options).find("has no accelerometer section"),
            std::string::npos);
  EXPECT_NE(
      RefusalOf(Handheld("  population_sd:\n    bias_dps: [0.1, 0.1, 0.1]\n"), options)
          .find("gyroscope.population_sd"),
      std::string::npos);
  PlanOptions no_move = options;
  no_move.transition_s = 0.0;
  EXPECT_NE(RefusalOf(Handheld(), no_move).find("--transition-s 0 must be > 0"),
            std::string::npos);
  StudyConfig left_out = Handheld();
  left_out.log.motions_left_out = {0};
  EXPECT_NE(RefusalOf(left_out, options).find("'log.motions_left_out'"),
            std::string::npos);
  // The accelerometer alone on the handheld takes no integration and no first rest.
  const StudyConfig accelerometer =
      PlanBaseStudy(Handheld(), Options({"accelerometer.bias<=0.5mg"}));
  EXPECT_FALSE(IntegratesGyroscope(accelerometer));
  EXPECT_EQ(StartSeconds(accelerometer), 0.0);
}

}  // namespace
}  // namespace mpcal::experiments::testing
