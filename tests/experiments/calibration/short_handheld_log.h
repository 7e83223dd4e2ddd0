// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The short handheld log the gyroscope calibration's tests share.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "estimators/base/units.h"
#include "estimators/gyro/gyro_integration.h"
#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/method.h"
#include "sim/log_generator.h"

namespace mpcal::experiments {

// `poses` poses by hand, 3 s each at 100 Hz after 20 s static, 2 s moves with a 5 deg
// wobble and a twist of up to 30 deg, +-10 % jitter; log_imu.yaml's truth with a
// gyro of 0.1 deg/s per sample and 4.7 mg for the accelerometer.
inline sim::LogOptions ShortHandheldLog(int poses) {
  sim::LogOptions o;
  o.accelerometer.model = estimators::CalibrationModel::FromParts(
      {0.004, -0.003, 0.006}, {0.1177, -0.0785, 0.1961},
      {DegToRad(0.08), DegToRad(-0.05), DegToRad(0.12)});
  o.accelerometer.noise.white_sigma = MilliGToMps2(4.7);
  o.gyroscope.model = estimators::CalibrationModel::FromParts(
      {0.002, 0.003, -0.002}, {DegToRad(0.3), DegToRad(-0.2), DegToRad(0.1)},
      {DegToRad(0.03), DegToRad(0.05), DegToRad(-0.04)});
  o.gyroscope.noise.white_sigma = DegToRad(0.1);
  o.gyroscope_rotation_rad = Eigen::Vector3d(0.5, -0.8, 0.3) * kRadPerDeg;
  o.positions = sim::MakePositionSet("fibonacci:" + std::to_string(poses));
  o.samples_per_position = 300;
  o.sample_rate_hz = 100.0;
  o.motion = {.initial_static_s = 20.0,
              .motion_s = 2.0,
              .handheld_rad = DegToRad(5.0),
              .twist_rad = DegToRad(30.0),
              .timestamp_jitter = 0.1};
  return o;
}

// One such log calibrated: the accelerometer by MPM on the log's rests, then the gyro
// by integration with `options`.
struct ShortLogFit {
  estimators::IntegrationData data;
  estimators::CalibrationModel accelerometer;
  estimators::GyroEstimate estimate;
  estimators::GyroParamMatrix covariance;  // max(1, sigma0^2) a priori, as reported
};

inline ShortLogFit FitShortLog(const sim::LogOptions& log, std::uint64_t seed,
                               const estimators::IntegrationOptions& options) {
  const sim::SyntheticLog l = sim::GenerateLog(log, seed);
  ShortLogFit fit;
  fit.data = estimators::IntegrationDataFromIntervals(
      l.t, l.accelerometer, l.gyroscope, sim::RestRanges(l),
      log.accelerometer.noise.white_sigma, log.gyroscope.noise.white_sigma);
  std::vector<estimators::StaticObservation> obs;
  for (const estimators::StaticPose& p : fit.data.poses) {
    obs.push_back({.mean = p.accelerometer_mean,
                   .sample_count = p.samples,
                   .sigma = fit.data.accelerometer_sigma,
                   .direction = std::nullopt});
  }
  const estimators::Estimate accel =
      estimators::Calibrate(estimators::Method::kNorm, obs, log.gravity_mps2);
  EXPECT_TRUE(accel.ok()) << accel.message;
  fit.accelerometer = estimators::CalibrationModel(accel.xi);
  fit.estimate = estimators::CalibrateGyroByIntegration(fit.data, fit.accelerometer,
                                                        log.gravity_mps2, options);
  EXPECT_TRUE(fit.estimate.ok()) << fit.estimate.message;
  fit.covariance = std::max(1.0, fit.estimate.variance_factor) * fit.estimate.covariance;
  return fit;
}

}  // namespace mpcal::experiments
