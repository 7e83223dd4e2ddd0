// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What a calibration file that ParseCalibrationFile accepts must give (shared by
// calibration_file_fuzz and its replay test): one or two sensors, each with a finite
// offset and a finite matrix with a finite, non-zero determinant, so that
// x = matrix (l - offset) is defined.

#include <Eigen/LU>
#include <cmath>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_file.h"

namespace mpcal::experiments::fuzzing {

// "" when every one of `calibrations` (one, or an IMU file's two) keeps those
// promises; else the broken one.
inline std::string CalibrationFileProblem(
    const std::vector<AppliedCalibration>& calibrations) {
  if (calibrations.empty() || calibrations.size() > 2) return "not one or two sensors";
  for (const AppliedCalibration& calibration : calibrations) {
    if (!calibration.offset.allFinite()) return "an offset that is not finite";
    if (!calibration.matrix.allFinite()) return "a matrix that is not finite";
    const double determinant = calibration.matrix.determinant();
    if (!std::isfinite(determinant) || determinant == 0.0) return "a singular matrix";
  }
  return "";
}

}  // namespace mpcal::experiments::fuzzing
