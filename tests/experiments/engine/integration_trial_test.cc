// SPDX-License-Identifier: BSD-3-Clause
// One trial of the integration method as the engine will run it, against its bound:
// Monte Carlo RMS of each of the 12 within sampling error of the bound, for the
// ADIS16354's white noise on a handheld design (the motion of the seed, the noise of
// each trial).
#include "experiments/engine/integration_trial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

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

// M = 400 trials: RMS within 5 RMS / sqrt(2 M) = 17.7 % of the bound's sigma (the
// RMS of M normal errors has a relative sd of 1/sqrt(2 M)), mean within 5 sigma /
// sqrt(M). The accelerometer is calibrated on each trial's poses, so its error is
// in both the trials and the bound (K_a of gyro_integration.h).
TEST(IntegrationTrial, MonteCarloSpreadIsTheBound) {
  const IntegrationDesign design = HandheldDesign();
  constexpr std::uint64_t kSeed = 17;
  const estimators::GyroParamMatrix bound = IntegrationBound(design, kSeed);
  const estimators::GyroParamVector truth =
      estimators::GyroFrameModel(design.log.gyroscope.model,
                                 design.log.gyroscope_rotation_rad)
          .xi();
  constexpr int kTrials = 400;
  GyroErrorSums errors;
  for (int trial = 0; trial < kTrials; ++trial) {
    const IntegrationTrialResult r = RunIntegrationTrial(design, kSeed, trial);
    ASSERT_TRUE(r.gyroscope.ok()) << "trial " << trial << ": " << r.gyroscope.message;
    errors.Add(r.gyroscope.xi - truth);
  }
  ExpectSpreadAtTheBound(errors, bound);
}

TEST(IntegrationTrial, NeedsAWhiteSigmaForBothSensors) {
  IntegrationDesign design = HandheldDesign();
  design.log.accelerometer.noise.white_sigma = 0.0;
  EXPECT_THROW(RunIntegrationTrial(design, 1, 0), std::invalid_argument);
  EXPECT_THROW(IntegrationBound(design, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments
