// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The IMU the gyroscope estimators' tests simulate: log_imu.yaml's accelerometer and
// a gyroscope with a frame rotation of about a degree (SI).
#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

inline CalibrationModel AccelTruth() {
  return CalibrationModel::FromParts({0.004, -0.003, 0.006}, {0.12, -0.08, 0.2},
                                     {0.0014, -0.0009, 0.0021});
}

inline GyroFrameModel GyroTruth() {
  return GyroFrameModel(
      CalibrationModel::FromParts({0.002, 0.003, -0.002}, {0.005, -0.0035, 0.0017},
                                  {0.0005, 0.0009, -0.0007}),
      Eigen::Vector3d(0.01, -0.02, 0.015));
}

}  // namespace mpcal::estimators
