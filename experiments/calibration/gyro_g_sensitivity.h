// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Whether the gyroscope's rests show g-sensitivity, which the integration fit does
// not model: a reading that follows the specific force, l = ... + G f, G 3 x 3
// [rad/s per m/s^2]. At rest k the fit's (BIAS) rows (estimators/gyro/
// gyro_integration.h) leave
//
//   e_k = g_k - l_k,   l_k = b, or T R^T w_e,k + b with the Earth's rate,
//
// of covariance sigma_g^2 / N_k I and independent of the motions' noise, which the
// rows' fitted parameters do not enter but through b. Regressing e_k on
// [I_3, f_k^T (x) I_3] (b once more, and the nine of G; f_k = T_a^-1 (a_k - b_a), the
// calibrated accelerometer's mean) by least squares weighted N_k / sigma_g^2, the
// drop of chi2 from b alone to b and G is chi-square with 9 degrees of freedom
// when G = 0 (a linear model with Gaussian noise [Koch1999]):
//
//   p = P(chi2_9 > drop)                                               (GSENS)
//
// A small p says the data need g-sensitivity; the fit then leaves it in b and in the
// rotations, and σ0 shows it.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "estimators/gyro/gyro_integration.h"
#include "estimators/model/calibration_model.h"

namespace mpcal::experiments {

inline constexpr double kGSensitivityP = 1e-3;  // below it, a note names it

struct GSensitivityCheck {
  double chi2 = 0.0;  // the drop above
  int degrees_of_freedom = 9;
  double p_value = 1.0;
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Zero();  // G [rad/s per m/s^2]
};

// (GSENS) at the fitted gyroscope `estimate` (its earth_rate when modelled), or none
// when the rests' specific forces do not span the nine (fewer than 4 poses in
// general position).
std::optional<GSensitivityCheck> CheckGSensitivity(
    const estimators::IntegrationData& data, const estimators::CalibrationModel& accel,
    const estimators::GyroEstimate& estimate);

}  // namespace mpcal::experiments
