// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The gyroscope's error model when it is calibrated against the accelerometer's
// frame (the integration method, gyro_integration.h): the paper's Eq. (4) in the
// gyroscope's own frame, then the rotation from that frame into the
// accelerometer's,
//
//   l = T(xi) R(rho)^T w_a + b,      w_a = R(rho) T(xi)^-1 (l - b)           (G)
//
//   xi_g = [SF_x SF_y SF_z  b_x b_y b_z  th_yz th_zy th_zx  rho_x rho_y rho_z]
//
//   w_a  rate in the accelerometer's frame (the frame of its own Eq. (4): its x
//        sense axis, y in the plane of its x and y axes) [rad/s]
//   T, b the paper's lower-triangular matrix and bias of the first nine entries
//   R    exp([rho]x), rho the rotation vector of the gyroscope's frame relative to
//        the accelerometer's [rad]
//
// T R^T is then any invertible matrix with a positive determinant, and the pair is
// unique: T R^T is its LQ decomposition with T's diagonal > 0. MMPM's norm
// condition |T^-1 (l - b)| = K is the same for every rho (R preserves norms), so
// rho is what the integration method adds; it is 0 when both sensors' x axes and
// xy planes coincide. The first nine entries keep the paper's meaning and order.

#include <Eigen/Core>

#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

inline constexpr int kNumGyroParams = 12;
inline constexpr int kRhoX = 9;  // rho_x, rho_y, rho_z follow
using GyroParamVector = Eigen::Matrix<double, kNumGyroParams, 1>;
using GyroParamMatrix = Eigen::Matrix<double, kNumGyroParams, kNumGyroParams>;
using GyroJacobian = Eigen::Matrix<double, 3, kNumGyroParams>;

// "sf_x" .. "theta_zx" as ParamName, then "rho_x", "rho_y", "rho_z".
std::string_view GyroParamName(int index);

class GyroFrameModel {
 public:
  GyroFrameModel() = default;
  // Throws what CalibrationModel throws for the first nine, and
  // std::invalid_argument "rho_y = nan: must be finite" for the rotation.
  explicit GyroFrameModel(const GyroParamVector& xi);
  GyroFrameModel(const CalibrationModel& paper, const Eigen::Vector3d& rho_rad);
  // Whether xi is a valid model (CalibrationModel::Admits and a finite rho).
  static bool Admits(const GyroParamVector& xi);

  const CalibrationModel& paper() const { return paper_; }  // T, b of Eq. (4)
  const Eigen::Vector3d& rho_rad() const { return rho_; }
  GyroParamVector xi() const;
  const Eigen::Matrix3d& R() const { return r_; }

  // l = T R^T w_a + b                                                       (G)
  Eigen::Vector3d Forward(const Eigen::Vector3d& w_a) const;
  // w_a = R T^-1 (l - b)                                                    (G)
  Eigen::Vector3d Inverse(const Eigen::Vector3d& l) const;
  // d w_a / d xi_g at fixed l (3 x 12): with x = T^-1 (l - b),
  //   [R dx/dxi (CalibrationModel::InverseJacobianParams),  -R [x]x J_r(rho)]
  // since d exp(rho + d) = exp(rho) exp(J_r(rho) d) (so3.h).
  GyroJacobian InverseJacobianParams(const Eigen::Vector3d& l) const;
  // d w_a / d l = R T^-1.
  Eigen::Matrix3d InverseJacobianObservation() const;

 private:
  CalibrationModel paper_;
  Eigen::Vector3d rho_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d rho_jacobian_ = Eigen::Matrix3d::Identity();  // J_r(rho)
};

}  // namespace mpcal::estimators
