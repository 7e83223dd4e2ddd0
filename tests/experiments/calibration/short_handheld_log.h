// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The short handheld log the gyroscope calibration's tests share.
#include <string>

#include "estimators/base/units.h"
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

}  // namespace mpcal::experiments
