// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/calibration_model.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"

namespace mpcal::estimators {

std::string_view ParamName(int index) {
  static constexpr std::array<std::string_view, kNumParams> kNames = {
      "sf_x", "sf_y", "sf_z", "b_x", "b_y", "b_z", "theta_yz", "theta_zy", "theta_zx"};
  if (index < 0 || index >= kNumParams) {
    throw std::invalid_argument("ParamName: index " + std::to_string(index) +
                                " is outside [0, 9)");
  }
  return kNames[static_cast<std::size_t>(index)];
}

namespace {

// The index of the first parameter that breaks the invariant, or -1. Cheap: the
// Gauss-Helmert loop checks every iterate.
int FirstViolation(const ParamVector& xi) {
  for (int j = 0; j < kNumParams; ++j) {
    if (!std::isfinite(xi[j]) || (j <= kSfZ && !(1.0 + xi[j] > 0.0))) return j;
  }
  return -1;
}

}  // namespace

CalibrationModel::CalibrationModel(const ParamVector& xi) : xi_(xi) {
  const int j = FirstViolation(xi);
  if (j < 0) return;
  const std::string name(ParamName(j));
  const std::string value = name + " = " + NumberText(xi[j]);
  throw std::invalid_argument(
      "CalibrationModel: " +
      (std::isfinite(xi[j])
           ? value + ": 1 + " + name + " must be > 0 (T invertible, the axis not flipped)"
           : value + " must be finite"));
}

bool CalibrationModel::Admits(const ParamVector& xi) { return FirstViolation(xi) < 0; }

CalibrationModel CalibrationModel::FromParts(const Eigen::Vector3d& scale_factor,
                                             const Eigen::Vector3d& bias,
                                             const Eigen::Vector3d& theta_rad) {
  ParamVector xi;
  xi << scale_factor, bias, theta_rad;
  return CalibrationModel(xi);
}

Eigen::Matrix3d CalibrationModel::T() const {
  Eigen::Matrix3d t;
  t << 1.0 + xi_[kSfX], 0.0, 0.0,  // (4)
      -xi_[kThetaYz], 1.0 + xi_[kSfY], 0.0, xi_[kThetaZy], -xi_[kThetaZx],
      1.0 + xi_[kSfZ];
  return t;
}

Eigen::Vector3d CalibrationModel::Forward(const Eigen::Vector3d& x) const {
  // l = T x + b (4), T lower triangular, written out (forming T cost more than this).
  return {(1.0 + xi_[kSfX]) * x[0] + xi_[kBiasX],
          (-xi_[kThetaYz] * x[0] + (1.0 + xi_[kSfY]) * x[1]) + xi_[kBiasY],
          (xi_[kThetaZy] * x[0] - xi_[kThetaZx] * x[1] + (1.0 + xi_[kSfZ]) * x[2]) +
              xi_[kBiasZ]};
}

namespace {

// x = T^-1 u by forward substitution, written out: Eigen's generic triangular solver
// does not unroll for 3 x 3 and dominates the Gauss-Helmert loop otherwise.
Eigen::Vector3d SolveLower(const ParamVector& xi, const Eigen::Vector3d& u) {
  const double x0 = u[0] / (1.0 + xi[kSfX]);
  const double x1 = (u[1] + xi[kThetaYz] * x0) / (1.0 + xi[kSfY]);
  const double x2 = (u[2] - xi[kThetaZy] * x0 + xi[kThetaZx] * x1) / (1.0 + xi[kSfZ]);
  return {x0, x1, x2};
}

}  // namespace

Eigen::Vector3d CalibrationModel::Inverse(const Eigen::Vector3d& l) const {
  return SolveLower(xi_, l - bias());
}

ParamJacobian CalibrationModel::ForwardJacobian(const Eigen::Vector3d& x) const {
  ParamJacobian j = ParamJacobian::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    j(axis, kSfX + axis) = x[axis];
    j(axis, kBiasX + axis) = 1.0;
  }
  j(1, kThetaYz) = -x[0];
  j(2, kThetaZy) = x[0];
  j(2, kThetaZx) = -x[1];
  return j;
}

Eigen::Matrix3d CalibrationModel::InverseJacobianObservation() const {
  Eigen::Matrix3d inverse;
  for (int c = 0; c < 3; ++c) inverse.col(c) = SolveLower(xi_, Eigen::Vector3d::Unit(c));
  return inverse;
}

ParamJacobian CalibrationModel::InverseJacobianParams(const Eigen::Vector3d& l) const {
  const ParamJacobian forward = ForwardJacobian(Inverse(l));
  ParamJacobian j;
  for (int c = 0; c < kNumParams; ++c) j.col(c) = -SolveLower(xi_, forward.col(c));
  return j;
}

NormConditionLinearizer::NormConditionLinearizer(const CalibrationModel& model, double K)
    : t_inverse_(model.InverseJacobianObservation()),
      bias_(model.bias()),
      k_squared_(K * K) {}

NormCondition LinearizeNormCondition(const CalibrationModel& model,
                                     const Eigen::Vector3d& l, double K) {
  return NormConditionLinearizer(model, K)(l);
}

}  // namespace mpcal::estimators
