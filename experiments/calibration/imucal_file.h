// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// imucal's calibration file (its FerrarisCalibrationInfo as JSON, [Ferraris1995]):
// "cal_type": "Ferraris", "_format_version": "2.0.0", the units and a comment, and
//
//   a = R_a^-1 K_a^-1 (acc_raw - b_a)                      [acc_unit: m/s^2]
//   w = R_g^-1 K_g^-1 (gyr_raw - K_ga a - b_g)             [gyr_unit: deg/s or rad/s]
//
//   K   diagonal scale (raw units per output unit), R a misalignment whose rows are
//       unit vectors, b the bias (raw units), K_ga the gyroscope's g-sensitivity.
//
// From mpcal's correction x = M (l - o) (calibration_file.h: SI per log unit): the
// forward matrix F = M^-1 (log units per SI, deg/s for the gyroscope as imucal
// writes it), split F = K R with K = diag(|F_1|, |F_2|, |F_3|) (the row norms) and
// R = K^-1 F: exact for any invertible F (no row is zero), and what imucal's own
// fit makes (its Eq. 22-23: K_a from the row norms of U_a_d / 2g). b = o; K_ga = 0
// (mpcal models no g-sensitivity). A sensor mpcal did not calibrate is written as
// the identity (K = R = I, b = 0) with null units, and not applied when read.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_file.h"

namespace mpcal::experiments {

struct ImucalSensor {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::optional<std::string> unit;       // acc_unit | gyr_unit (null: not calibrated)
  std::optional<std::string> from_unit;  // from_acc_unit | from_gyr_unit
};

struct ImucalCalibration {
  ImucalSensor acc, gyr;
  Eigen::Matrix3d K_ga = Eigen::Matrix3d::Zero();
  std::optional<std::string> comment;
  std::string format_version = "2.0.0";
};

// mpcal's calibrations (one sensor, or an IMU's two) in imucal's form.
ImucalCalibration ImucalFromCalibrations(
    std::span<const AppliedCalibration> calibrations);

// The file's text (indented as imucal writes it; every double as the shortest text
// that reads back as the same double, so write -> read -> write is the identity).
std::string ImucalJson(const ImucalCalibration& calibration);

// Whether `text` is a JSON object with "cal_type" (imucal's files, not mpcal's).
bool IsImucalJson(const std::string& text);

// Reads imucal's file. Throws ConfigError naming `source` and the key: not JSON; a
// cal_type other than Ferraris; a _format_version other than 2.x; a missing or
// mistyped K_a, R_a, b_a, K_g, R_g, K_ga, b_g (3 x 3 or 3 finite numbers); K not
// diagonal with positive entries; R or K R singular; a unit that is not a string or
// null; acc_unit other than m/s^2, gyr_unit other than deg/s or rad/s.
ImucalCalibration ParseImucalJson(const std::string& text, const std::string& source);

// What `mpcal apply` does with it: the accelerometer (columns 0,1,2,3) and the
// gyroscope (0,4,5,6), those with null units left out, x = M (l - b) with
// M = (K R)^-1 in SI. ConfigError naming K_ga when it is not zero (its cross term is
// no correction of one sensor's columns) or when no sensor is calibrated.
std::vector<AppliedCalibration> AppliedFromImucal(const ImucalCalibration& calibration,
                                                  const std::string& source);

}  // namespace mpcal::experiments
