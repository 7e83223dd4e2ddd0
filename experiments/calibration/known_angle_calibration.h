// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The imu's gyroscope by turns of known angle (estimators/gyro/known_angle.h): with
// the turns given, the rests are the accelerometer's used intervals (a six-face
// session's faces); without, the rests and the turns between them are found in the
// gyroscope's readings (known_angle_turns.h: the accelerometer cannot see a turn
// about the vertical). The white noise per
// sample pooled over the rests as for the integration method (imu_calibration.h).
// The reported covariance is max(1, sigma0^2) times the bound (J), as for every fit
// of a log; the fit is refused (CalibrationError) when the turns do not determine the
// twelve (an axis without a turn, naming it) or leave a parameter beyond SF 0.1,
// bias 0.1 rad/s, angle 5 deg.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/calibration/imu_calibration.h"

namespace mpcal::experiments {

// Fills gyro's method, poses, sigma, estimate, covariance and segments from the
// gyroscope's readings in SI; `rests` are the accelerometer's. Throws ConfigError for
// a given turn that is not one (GivenTurns) and CalibrationError as above.
void CalibrateGyroscopeByKnownAngles(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> gyro_si,
                                     std::span<const estimators::SampleRange> rests,
                                     const CalibrationRequest& request,
                                     const std::string& source,
                                     GyroCalibrationResult& gyro);

}  // namespace mpcal::experiments
