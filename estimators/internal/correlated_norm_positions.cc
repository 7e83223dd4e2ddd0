// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/correlated_norm_positions.h"

#include <stdexcept>
#include <string>

#include "estimators/internal/norm_positions.h"

namespace mpcal::estimators {

void CorrelatedNormPositions::Load(std::span<const StaticObservation> observations,
                                   const PositionCovariance& covariance) {
  const auto n = static_cast<Eigen::Index>(observations.size());
  if (covariance.positions() != n) {
    throw std::invalid_argument("CorrelatedNormPositions: the covariance has " +
                                std::to_string(covariance.positions()) +
                                " positions, the fit " + std::to_string(n) +
                                " observations");
  }
  covariance_ = &covariance;
  reading_.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    reading_.row(i) = observations[static_cast<std::size_t>(i)].mean.transpose();
  }
  adjusted_ = reading_;  // L_0 = l
  B_.resize(n, 3);
  step_.resize(n, 3);
  A_.resize(n, kNumParams);
  X_.resize(n, kNumParams);
  M_.resize(n, n);
  w_.resize(n);
  lambda_.resize(n);
  misclosure_.resize(n);
}

bool CorrelatedNormPositions::Linearize(const CalibrationModel& model, double K,
                                        ParamMatrix& normal, ParamVector& rhs) {
  const Eigen::Matrix3d t_inverse = model.InverseJacobianObservation();  // T^-1
  const Eigen::Vector3d b = model.bias();
  for (Eigen::Index i = 0; i < reading_.rows(); ++i) {
    const Eigen::Vector3d L = adjusted_.row(i).transpose();
    const Eigen::Vector3d x = t_inverse * (L - b);
    const NormRow r = NormRowAtInput(t_inverse, x, 1.0);
    A_.row(i) = r.a;
    B_.row(i) = -r.a.segment<3>(kBiasX).transpose();  // B = -A_b
    const Eigen::Vector3d l = reading_.row(i).transpose();
    w_[i] = x.squaredNorm() - K * K + B_.row(i).dot((l - L).transpose());  // (5), (8)
  }
  M_.noalias() = B_ * B_.transpose();
  M_.array() *= covariance_->matrix().array();  // M_ij = C_ij B_i B_j^T
  factor_.compute(M_);
  if (factor_.info() != Eigen::Success) return false;
  X_ = A_;
  factor_.matrixL().solveInPlace(X_);  // X = R^-1 A
  misclosure_ = w_;
  factor_.matrixL().solveInPlace(misclosure_);  // R^-1 w
  normal.noalias() = X_.transpose() * X_;       // (9)
  rhs.noalias() = X_.transpose() * misclosure_;
  return true;
}

void CorrelatedNormPositions::Adjust(const ParamVector& delta) {
  lambda_.noalias() = A_ * delta;
  lambda_ += w_;
  factor_.solveInPlace(lambda_);                   // lambda = M^-1 (w + A Delta)
  step_ = B_.array().colwise() * lambda_.array();  // row j: lambda_j B_j
  adjusted_ = reading_;
  adjusted_.noalias() -= covariance_->matrix() * step_;  // (10)
}

}  // namespace mpcal::estimators
