// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/mounting_rotation.h"

#include <Eigen/Geometry>

#include "estimators/model/so3.h"

namespace mpcal::estimators {

Eigen::Matrix3d MountingMatrix(const Eigen::Vector3d& phi_rad) {
  return RotationExp(phi_rad).toRotationMatrix();
}

Eigen::Vector3d MountedForward(const CalibrationModel& model,
                               const Eigen::Vector3d& phi_rad,
                               const Eigen::Vector3d& x_f) {
  return model.Forward(MountingMatrix(phi_rad).transpose() * x_f);  // (M1)
}

Eigen::Vector3d MountedInverse(const CalibrationModel& model,
                               const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& l) {
  return MountingMatrix(phi_rad) * model.Inverse(l);  // (M2)
}

MountedJacobian MountedForwardJacobian(const CalibrationModel& model,
                                       const Eigen::Vector3d& phi_rad,
                                       const Eigen::Vector3d& x_f) {
  const Eigen::Vector3d x_s = MountingMatrix(phi_rad).transpose() * x_f;
  MountedJacobian J;
  J.leftCols<kNumParams>() = model.ForwardJacobian(x_s);
  J.rightCols<3>() = model.T() * Skew(x_s) * RightJacobian(phi_rad);
  return J;
}

std::optional<MountedParameters> SplitMountedMatrix(const Eigen::Matrix3d& A,
                                                    const Eigen::Vector3d& b) {
  Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d Q;  // rows q_k: R^T
  for (int row = 0; row < 3; ++row) {
    Eigen::Vector3d v = A.row(row).transpose();
    for (int k = 0; k < row; ++k) {  // modified Gram-Schmidt: project one q at a time
      T(row, k) = Q.row(k).dot(v);
      v -= T(row, k) * Q.row(k).transpose();
    }
    T(row, row) = v.norm();
    if (!(T(row, row) > 0.0)) return std::nullopt;
    Q.row(row) = v.transpose() / T(row, row);
  }
  if (!(Q.determinant() > 0.0)) return std::nullopt;  // det A < 0: an axis flipped
  ParamVector xi;
  xi.segment<3>(kSfX) = T.diagonal().array() - 1.0;
  xi.segment<3>(kBiasX) = b;
  xi[kThetaYz] = -T(1, 0);  // T of Eq. (4)
  xi[kThetaZy] = T(2, 0);
  xi[kThetaZx] = -T(2, 1);
  if (!CalibrationModel::Admits(xi)) return std::nullopt;
  const Eigen::Matrix3d R = Q.transpose();
  return MountedParameters{CalibrationModel(xi), RotationLog(Eigen::Quaterniond(R))};
}

}  // namespace mpcal::estimators
