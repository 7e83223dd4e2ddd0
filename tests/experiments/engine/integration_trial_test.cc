// SPDX-License-Identifier: BSD-3-Clause
// One trial of the integration method as the engine will run it, against its bound:
// Monte Carlo RMS of each of the 12 within sampling error of the bound, for the
// ADIS16354's white noise on a handheld design (the motion of the seed, the noise of
// each trial).
#include "experiments/engine/integration_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "sim/recorded_motion.h"
#include "tests/experiments/engine/gyro_spread_check.h"

namespace mpcal::experiments {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// 20 poses by hand (3 s each at 100 Hz, 2 s moves with a 5 deg wobble and a random
// twist of up to 30 deg, 30 s static first, +-10 % jitter); log_imu.yaml's truth.
IntegrationDesign HandheldDesign() {
  IntegrationDesign d;
  sim::LogOptions& o = d.log;
  o.accelerometer.model = estimators::CalibrationModel::FromParts(
      {0.004, -0.003, 0.006}, {0.1177, -0.0785, 0.1961},
      {0.08 * kDegree, -0.05 * kDegree, 0.12 * kDegree});
  o.accelerometer.noise.white_sigma = 4.7e-3 * 9.80665;
  o.gyroscope.model = estimators::CalibrationModel::FromParts(
      {0.002, 0.003, -0.002}, {0.3 * kDegree, -0.2 * kDegree, 0.1 * kDegree},
      {0.03 * kDegree, 0.05 * kDegree, -0.04 * kDegree});
  o.gyroscope.noise.white_sigma = 0.6 * kDegree;
  o.gyroscope_rotation_rad = Eigen::Vector3d(0.5, -0.8, 0.3) * kDegree;
  o.positions = sim::MakePositionSet("fibonacci:20");
  o.samples_per_position = 300;
  o.sample_rate_hz = 100.0;
  o.motion = {.initial_static_s = 30.0,
              .motion_s = 2.0,
              .handheld_rad = DegToRad(5.0),
              .twist_rad = DegToRad(30.0),
              .timestamp_jitter = 0.1};
  return d;
}

// The spread of `trials` trials of `design` against its bound (gyro_spread_check.h).
void ExpectTrialsAtTheBound(const IntegrationDesign& design, std::uint64_t seed,
                            int trials) {
  const estimators::GyroParamMatrix bound = IntegrationBound(design, seed);
  const estimators::GyroParamVector truth =
      estimators::GyroFrameModel(design.log.gyroscope.model,
                                 design.log.gyroscope_rotation_rad)
          .xi();
  GyroErrorSums errors;
  for (int trial = 0; trial < trials; ++trial) {
    const IntegrationTrialResult r = RunIntegrationTrial(design, seed, trial);
    ASSERT_TRUE(r.gyroscope.ok()) << "trial " << trial << ": " << r.gyroscope.message;
    errors.Add(r.gyroscope.xi - truth);
  }
  ExpectSpreadAtTheBound(errors, bound);
}

// M = 400 trials: RMS within 5 RMS / sqrt(2 M) = 17.7 % of the bound's sigma (the
// RMS of M normal errors has a relative sd of 1/sqrt(2 M)), mean within 5 sigma /
// sqrt(M). The accelerometer is calibrated on each trial's poses, so its error is
// in both the trials and the bound (K_a of gyro_integration.h).
TEST(IntegrationTrial, MonteCarloSpreadIsTheBound) {
  ExpectTrialsAtTheBound(HandheldDesign(), 17, 400);
}

// The handheld design's own motion as a recorded one (a study's log.motion): its
// trajectory at the sample times of its log, the rests closed by the fit's own
// scheme (sim::CloseRests), as calibrate writes a log's motion.
std::shared_ptr<const sim::RecordedMotion> RecordedMotionOf(const IntegrationDesign& d,
                                                            std::uint64_t seed) {
  const sim::SyntheticLog log = sim::GenerateLog(d.log, seed);
  const sim::LogTrajectory trajectory(d.log, seed);
  sim::RecordedMotion motion{.name = "handheld"};
  motion.t = log.t;
  for (const double t : log.t) {
    const sim::LogState state = trajectory.At(t);
    motion.specific_force_mps2.push_back(state.specific_force_mps2);
    motion.rate_radps.push_back(state.rate_radps);
  }
  motion.rests = sim::RestRanges(log);
  sim::CloseRests(motion, d.log.gravity_mps2);
  return std::make_shared<const sim::RecordedMotion>(std::move(motion));
}

// Both sensors' white noise times `factor`.
IntegrationDesign Scaled(IntegrationDesign d, double factor) {
  d.log.accelerometer.noise.white_sigma *= factor;
  d.log.gyroscope.noise.white_sigma *= factor;
  return d;
}

// On a recorded motion whose rests its rates close, a trial at 1e-9 of the noise
// recovers the twelve to 1e-9 of their bound at the design's noise (the estimate
// moves with the noise, by the bound scaled by 1e-9; 5 of those) plus 1e-13, the
// rounding of the rotations' sums (~1e3 steps of 1e-16) through the fit. The truth's
// SF of 2e-3 and angles of ~1e-2 rad are far beyond that, so the fit's start (zero
// but the bias) was not already the answer.
TEST(IntegrationTrial, ARecordedMotionIsRecoveredNoiseFree) {
  IntegrationDesign design = HandheldDesign();
  design.motion = RecordedMotionOf(design, 17);
  const estimators::GyroParamMatrix bound = IntegrationBound(design, 17);
  const IntegrationDesign quiet = Scaled(design, 1e-9);
  const estimators::GyroParamVector truth =
      estimators::GyroFrameModel(design.log.gyroscope.model,
                                 design.log.gyroscope_rotation_rad)
          .xi();
  for (const std::uint64_t trial : {0u, 1u}) {
    const IntegrationTrialResult r = RunIntegrationTrial(quiet, 17, trial);
    ASSERT_TRUE(r.gyroscope.ok()) << r.gyroscope.message;
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      EXPECT_NEAR(r.gyroscope.xi[j], truth[j], 5e-9 * std::sqrt(bound(j, j)) + 1e-13)
          << estimators::GyroParamName(j);
    }
  }
  EXPECT_GT(std::abs(truth[estimators::kSfX]), 1e-3);
}

// The same recorded motion's Monte Carlo against its bound, as for the generated
// motion above, at M = 200 trials (RMS within 25 % of the bound's sigma). The trials
// share the motion and draw their own noise.
TEST(IntegrationTrial, OnARecordedMotionTheSpreadIsItsBound) {
  IntegrationDesign design = HandheldDesign();
  constexpr std::uint64_t kSeed = 23;
  design.motion = RecordedMotionOf(design, kSeed);
  ExpectTrialsAtTheBound(design, kSeed, 200);
}

// As calibrate's prediction runs it: the bias observed at every rest and two
// motions left out (as for clipping). The bound is then that fit's, which loses the
// two motions' information (every sigma at least the one with all motions, the
// scale factors' larger) and gains the later rests' on the bias (its sigma smaller);
// the spread of M = 200 trials is at it.
TEST(IntegrationTrial, AllRestsAndLeftOutMotionsHaveTheirOwnBound) {
  IntegrationDesign design = HandheldDesign();
  constexpr std::uint64_t kSeed = 29;
  design.motion = RecordedMotionOf(design, kSeed);
  const estimators::GyroParamMatrix first_rest = IntegrationBound(design, kSeed);
  IntegrationDesign all_rests = design;
  all_rests.options.bias = estimators::GyroBiasSource::kAllRests;
  const estimators::GyroParamMatrix every_motion = IntegrationBound(all_rests, kSeed);
  all_rests.motions_left_out = {4, 11};
  const estimators::GyroParamMatrix bound = IntegrationBound(all_rests, kSeed);
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_GE(bound(j, j), every_motion(j, j)) << estimators::GyroParamName(j);
  }
  EXPECT_GT(bound(estimators::kSfX, estimators::kSfX),
            1.01 * every_motion(estimators::kSfX, estimators::kSfX));
  EXPECT_LT(every_motion(estimators::kBiasX, estimators::kBiasX),
            first_rest(estimators::kBiasX, estimators::kBiasX));
  ExpectTrialsAtTheBound(all_rests, kSeed, 200);
  all_rests.motions_left_out = {19};  // 20 poses: motions 0 .. 18
  EXPECT_THROW(RunIntegrationTrial(all_rests, kSeed, 0), std::invalid_argument);
}

TEST(IntegrationTrial, NeedsAWhiteSigmaForBothSensors) {
  IntegrationDesign design = HandheldDesign();
  design.log.accelerometer.noise.white_sigma = 0.0;
  EXPECT_THROW(RunIntegrationTrial(design, 1, 0), std::invalid_argument);
  EXPECT_THROW(IntegrationBound(design, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments
