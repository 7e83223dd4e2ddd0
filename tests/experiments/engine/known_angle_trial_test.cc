// SPDX-License-Identifier: BSD-3-Clause
// One trial of the known-angle method as the engine runs it, against its bound:
// Monte Carlo RMS of each of the 12 within sampling error of the bound, for the
// ADIS16354's white noise on a six-face session (the motion of the seed, the noise
// of each trial), with one turn per axis and with turns in both senses.
#include "experiments/engine/known_angle_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "estimators/base/units.h"
#include "tests/experiments/engine/gyro_spread_check.h"

namespace mpcal::experiments {
namespace {

// The six faces by hand (2 s each at 100 Hz, 2 s moves with a 5 deg wobble and a
// random twist of up to 30 deg, 10 s static first, +-10 % jitter), a full turn of
// 4 s about each fixture axis; turntable_or_not.yaml's truth.
KnownAngleDesign SixFaceDesign(bool both_senses) {
  KnownAngleDesign d;
  sim::LogOptions& o = d.log;
  o.accelerometer.model = estimators::CalibrationModel::FromParts(
      {0.004, -0.003, 0.006}, {0.1177, -0.0785, 0.1961},
      {DegToRad(0.08), DegToRad(-0.05), DegToRad(0.12)});
  o.accelerometer.noise.white_sigma = 4.7e-3 * 9.80665;
  o.gyroscope.model = estimators::CalibrationModel::FromParts(
      {0.002, 0.003, -0.002}, {DegToRad(0.3), DegToRad(-0.2), DegToRad(0.1)},
      {DegToRad(0.03), DegToRad(0.05), DegToRad(-0.04)});
  o.gyroscope.noise.white_sigma = DegToRad(0.6);
  o.gyroscope_rotation_rad = Eigen::Vector3d(0.5, -0.8, 0.3) * DegToRad(1.0);
  o.positions = sim::MakePositionSet("six");
  o.samples_per_position = 200;
  o.sample_rate_hz = 100.0;
  o.motion = {.initial_static_s = 10.0,
              .motion_s = 2.0,
              .handheld_rad = DegToRad(5.0),
              .twist_rad = DegToRad(30.0),
              .timestamp_jitter = 0.1};
  o.known_angle_turns = sim::LogTurns{
      .angle_rad = 2.0 * std::numbers::pi, .turn_s = 4.0, .both_senses = both_senses};
  return d;
}

// M = 400 trials of each session: RMS within 5 RMS / sqrt(2 M) = 17.7 % of the
// bound's sigma (the RMS of M normal errors has a relative sd of 1/sqrt(2 M)), mean
// within 5 sigma / sqrt(M); 48 checks at 5 sigma, 6e-7 each. The trapezoid's
// discretisation error ((E) of segment_integral.h, <= 1.7e-4 rad a turn) is below
// 0.1 of the integral's noise (sqrt(D h) sigma = 2e-3 rad) and moves the RMS by
// < 0.5 %; the two samples a turn shares with each rest beside it correlate them by
// O(1/N) = 0.5 %.
TEST(KnownAngleTrial, MonteCarloSpreadIsTheBound) {
  for (const bool both : {false, true}) {
    SCOPED_TRACE(both ? "both senses" : "one sense");
    const KnownAngleDesign design = SixFaceDesign(both);
    constexpr std::uint64_t kSeed = 23;
    const estimators::GyroParamMatrix bound = KnownAngleTrialBound(design, kSeed);
    const estimators::GyroParamVector truth =
        estimators::GyroFrameModel(design.log.gyroscope.model,
                                   design.log.gyroscope_rotation_rad)
            .xi();
    constexpr int kTrials = 400;
    GyroErrorSums errors;
    for (int trial = 0; trial < kTrials; ++trial) {
      const estimators::GyroEstimate g = RunKnownAngleTrial(design, kSeed, trial);
      ASSERT_TRUE(g.ok()) << "trial " << trial << ": " << g.message;
      errors.Add(g.xi - truth);
    }
    ExpectSpreadAtTheBound(errors, bound);
  }
}

// The bias's bound is the rests' alone with one turn per axis (the turns' rows are
// fitted exactly by A): 9 rests, the first with the initial stretch, 1000 + 9 x 200
// samples, sigma^2 / 2800 to rounding. Both senses add three rests (3400 samples)
// and see the bias in the turns too: below sigma^2 / 3400.
TEST(KnownAngleTrial, TheBiasBoundIsTheRestsWithOneSenseAndLessWithBoth) {
  const double variance = std::pow(DegToRad(0.6), 2);
  const estimators::GyroParamMatrix one = KnownAngleTrialBound(SixFaceDesign(false), 3);
  const estimators::GyroParamMatrix both = KnownAngleTrialBound(SixFaceDesign(true), 3);
  for (int j = estimators::kBiasX; j < estimators::kBiasX + 3; ++j) {
    EXPECT_NEAR(one(j, j), variance / 2800.0, 1e-9 * variance / 2800.0)
        << estimators::GyroParamName(j);
    EXPECT_LT(both(j, j), variance / 3400.0) << estimators::GyroParamName(j);
  }
}

// The session's time, as scripts/mpcal_results/equal_time.py accounts for it: the
// initial rest S, six faces of N, five moves of M, and per turn its U samples and a
// rest of N (both senses: twice per axis).
TEST(KnownAngleTrial, TheSessionLastsItsRestsFacesMovesAndTurns) {
  constexpr std::int64_t S = 1000, N = 200, M = 200, U = 400;
  EXPECT_EQ(sim::LogTrajectory(SixFaceDesign(false).log, 1).num_samples(),
            S + 6 * N + 5 * M + 3 * (U + N));
  EXPECT_EQ(sim::LogTrajectory(SixFaceDesign(true).log, 1).num_samples(),
            S + 6 * N + 5 * M + 6 * (U + N));
}

TEST(KnownAngleTrial, NeedsTurnsAWhiteSigmaAndNoMountingRotation) {
  KnownAngleDesign no_turns = SixFaceDesign(false);
  no_turns.log.known_angle_turns.reset();
  KnownAngleDesign no_sigma = SixFaceDesign(false);
  no_sigma.log.gyroscope.noise.white_sigma = 0.0;
  KnownAngleDesign mounted = SixFaceDesign(false);
  mounted.log.mounting_rotation_rad = Eigen::Vector3d(0.0, 0.01, 0.0);
  for (const KnownAngleDesign& design : {no_turns, no_sigma, mounted}) {
    EXPECT_THROW(RunKnownAngleTrial(design, 1, 0), std::invalid_argument);
    EXPECT_THROW(KnownAngleTrialBound(design, 1), std::invalid_argument);
  }
}

// Poses without one along each fixture axis: the log refuses them, naming its member
// (which the study maps to its key 'positions').
TEST(KnownAngleTrial, PosesWithoutTheFixtureAxesAreRefusedByTheLog) {
  KnownAngleDesign design = SixFaceDesign(false);
  design.log.positions = sim::MakePositionSet("fibonacci:12");
  try {
    KnownAngleTrialBound(design, 1);
    ADD_FAILURE() << "no error";
  } catch (const sim::LogOptionsError& e) {
    EXPECT_EQ(e.member(), "known_angle_turns");
  }
}

}  // namespace
}  // namespace mpcal::experiments
