// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The calibration of an IMU from one log of both sensors, without a turntable: the
// accelerometer by MPM on its static intervals (log_calibration.h), then the
// gyroscope by the rotations between those same intervals [Tedaldi2014]
// (estimators/gyro/gyro_integration.h), its correction mapping into the
// accelerometer's frame.
//
// The gyroscope's white noise per sample is pooled over the same intervals by the
// accelerometer's rule (P), so each motion's integrated noise and each rest's mean
// weigh by the measured scatter. Its reported covariance is max(1, sigma0^2) times
// the fit's a-priori one (the bound of these residuals), as for the accelerometer.
// The fit is refused (CalibrationError) when it does not converge or leaves a
// parameter with an a-priori standard deviation beyond SF 0.1, bias 0.1 rad/s,
// angle 5 deg. Every rest is then checked to read zero (gyro_rests.h) and every
// motion's misfit against its noise (gyro_motions.h); those that fail are said in
// a note.

#include <Eigen/Core>
#include <span>
#include <string>

#include "estimators/gyro/gyro_integration.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/calibration/gyro_motions.h"
#include "experiments/calibration/gyro_rests.h"
#include "experiments/calibration/gyro_saturation.h"
#include "experiments/calibration/gyro_time_offset.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/calibration/log_units.h"

namespace mpcal::experiments {

struct GyroCalibrationResult {
  LogScale scale;  // of the gyroscope's columns (GyroscopeScale)
  estimators::GyroBiasSource bias = estimators::GyroBiasSource::kAllRests;
  int poses = 0;                      // the accelerometer's used intervals
  double sigma = 0.0;                 // pooled white noise per sample [rad/s]
  estimators::GyroEstimate estimate;  // [SI]
  // max(1, sigma0^2) times estimate.covariance.
  estimators::GyroParamMatrix covariance = estimators::GyroParamMatrix::Zero();
  std::vector<GyroRest> rests;           // one per pose, in time order (rests.csv)
  std::vector<ClippedMotion> clipped;    // the motions left out (gyro_saturation.h)
  std::vector<GyroMotionCheck> motions;  // one per motion, in order (motions.csv)
  GyroTimeOffset time_offset;            // its stream against the accelerometer's
  // What the calibration found at rest, one sentence each (printed, in the report).
  std::vector<std::string> notes;
};

// Where the bias came from, in words: calibration.json's bias_from and the report's.
std::string GyroBiasFrom(const GyroCalibrationResult& gyro);

struct ImuCalibrationResult {
  CalibrationResult accelerometer;
  GyroCalibrationResult gyroscope;
};

// request.sensor must be imu (std::invalid_argument otherwise): the accelerometer's
// part (AccelerometerRequest) as CalibrateLog calibrates it, the gyroscope's columns
// in GyroscopeScale. Throws ConfigError for a request Validate refuses (before any
// fit), what CalibrateLog throws, and CalibrationError for a gyroscope fit that fails
// or leaves parameters undetermined (naming them).
ImuCalibrationResult CalibrateImuLog(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> accelerometer,
                                     std::span<const Eigen::Vector3d> gyroscope,
                                     const CalibrationRequest& request,
                                     const std::string& source);

}  // namespace mpcal::experiments
