// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/gyro_frame_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/model/so3.h"

namespace mpcal::estimators {

std::string_view GyroParamName(int index) {
  static constexpr std::string_view kRho[] = {"rho_x", "rho_y", "rho_z"};
  if (index >= kRhoX && index < kNumGyroParams) return kRho[index - kRhoX];
  return ParamName(index);
}

GyroFrameModel::GyroFrameModel(const GyroParamVector& xi)
    : GyroFrameModel(CalibrationModel(xi.head<kNumParams>()), xi.tail<3>()) {}

GyroFrameModel::GyroFrameModel(const CalibrationModel& paper,
                               const Eigen::Vector3d& rho_rad)
    : paper_(paper), rho_(rho_rad) {
  for (int axis = 0; axis < 3; ++axis) {
    if (!std::isfinite(rho_[axis])) {
      throw std::invalid_argument(std::string(GyroParamName(kRhoX + axis)) + " = " +
                                  NumberText(rho_[axis]) + ": must be finite");
    }
  }
  r_ = RotationExp(rho_).toRotationMatrix();
  rho_jacobian_ = RightJacobian(rho_);
}

bool GyroFrameModel::Admits(const GyroParamVector& xi) {
  return CalibrationModel::Admits(xi.head<kNumParams>()) && xi.tail<3>().allFinite();
}

GyroParamVector GyroFrameModel::xi() const {
  GyroParamVector xi;
  xi << paper_.xi(), rho_;
  return xi;
}

Eigen::Vector3d GyroFrameModel::Forward(const Eigen::Vector3d& w_a) const {
  return paper_.Forward(r_.transpose() * w_a);  // (G)
}

Eigen::Vector3d GyroFrameModel::Inverse(const Eigen::Vector3d& l) const {
  return r_ * paper_.Inverse(l);  // (G)
}

GyroJacobian GyroFrameModel::InverseJacobianParams(const Eigen::Vector3d& l) const {
  const Eigen::Vector3d x = paper_.Inverse(l);
  GyroJacobian j;
  j.leftCols<kNumParams>() = r_ * paper_.InverseJacobianParams(l);
  j.rightCols<3>() = -r_ * Skew(x) * rho_jacobian_;
  return j;
}

Eigen::Matrix3d GyroFrameModel::InverseJacobianObservation() const {
  return r_ * paper_.InverseJacobianObservation();
}

}  // namespace mpcal::estimators
