// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The calibration of an IMU from one log of both sensors, without a turntable: the
// accelerometer by MPM on its static intervals (log_calibration.h), then the
// gyroscope by the rotations between those same intervals [Tedaldi2014]
// (estimators/gyro/gyro_integration.h), its correction mapping into the
// accelerometer's frame; or, for a six-face fixture session (GyroMethod kKnownAngle),
// the accelerometer by MPM or MSPM and the gyroscope by its turns of known angle
// about the fixture's axes [Ferraris1995] (known_angle_calibration.h), its
// correction mapping into the fixture's frame.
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
#include <optional>
#include <span>
#include <string>

#include "estimators/gyro/gyro_integration.h"
#include "estimators/gyro/integration_data.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/calibration/gyro_g_sensitivity.h"
#include "experiments/calibration/gyro_motions.h"
#include "experiments/calibration/gyro_rests.h"
#include "experiments/calibration/gyro_saturation.h"
#include "experiments/calibration/gyro_time_offset.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/calibration/log_units.h"

namespace mpcal::experiments {

// One turn of the known-angle method as the fit used it: where, about which of the
// fixture's axes, by which signed angle, and its misfit against its noise at the
// estimate (chi2 of estimators::KnownAngleResiduals; 0 for the only turn about its
// axis, which the fit takes exactly).
struct KnownAngleSegment {
  std::string name;
  double start_s = 0.0, end_s = 0.0;
  int axis = 0;
  double angle_rad = 0.0;
  double chi2 = 0.0;
};

// The integration fit's steps with the Earth's rate modelled: north's heading is
// weakly determined (its sd 0.5 rad on a 12-pose log at 0.1 deg/s a sample), and
// over that range its rows are not linear, so Levenberg-Marquardt takes more steps
// than the twelve alone: a median of ~20 and at most 108 on 200 such logs
// (gyro_earth_rate_test), against the solver's default of 100.
inline constexpr int kEarthRateFitSteps = 500;

struct GyroCalibrationResult {
  GyroMethod method = GyroMethod::kIntegration;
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
  // The site's latitude when the fit modelled the Earth's rate (estimate's
  // heading_rad and earth_rate then filled).
  std::optional<double> latitude_rad;
  // Whether the rests show g-sensitivity (gyro_g_sensitivity.h); none when they
  // cannot tell.
  std::optional<GSensitivityCheck> g_sensitivity;
  // Known angles: the turns, in time order, found or given (the rests and motions
  // above are the integration method's and stay empty).
  std::vector<KnownAngleSegment> segments;
  bool segments_given = false;  // from the request's rotation intervals
  // What the calibration found at rest, one sentence each (printed, in the report).
  std::vector<std::string> notes;
};

// Where the bias came from, in words: calibration.json's bias_from and the report's.
std::string GyroBiasFrom(const GyroCalibrationResult& gyro);

struct ImuCalibrationResult {
  CalibrationResult accelerometer;
  GyroCalibrationResult gyroscope;
};

// The accelerometer's used intervals in time order, as sample ranges: the rests
// the gyroscope's fit takes, one pose each.
std::vector<estimators::SampleRange> UsedRests(const CalibrationResult& accel);

// (P) of log_calibration.h over the rests, for the gyroscope's readings in SI (at
// least 1e-12 rad/s: the weight of a noise-free log).
double PooledGyroSigma(std::span<const double> t, std::span<const Eigen::Vector3d> si,
                       const std::vector<estimators::SampleRange>& rests);
// CalibrationError "<source>: <data> do not determine the gyroscope's <names> ..." for
// the parameters with an a-priori standard deviation beyond SF 0.1, bias 0.1 rad/s,
// angle 5 deg (or not > 0).
void CheckGyroDetermined(const estimators::GyroEstimate& estimate,
                         const std::string& data, const std::string& source);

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
