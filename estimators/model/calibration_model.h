// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The sensor error model of [Paper, Eq. (4)]: lower-triangular scale factor and
// non-orthogonality with respect to the X axis, plus a bias.
//
//   [l_x]   [ 1+SF_x     0        0    ] [x_x]   [b_x]
//   [l_y] = [ -th_yz   1+SF_y     0    ] [x_y] + [b_y]      l = T(xi) x + b     (4)
//   [l_z]   [  th_zy   -th_zx   1+SF_z ] [x_z]   [b_z]
//
//   xi = [SF_x SF_y SF_z  b_x b_y b_z  th_yz th_zy th_zx]                        (6)
//
//   x   true input: specific force [m/s^2] or angular rate [rad/s]
//   l   reading, same unit as x;  b  bias, same unit;  th  angles [rad];  SF  [1]
// The paper prints the last angle as "th_azz"; it is th_zx [Syed2007].
// Valid for small angles (the matrix is exact as written; "small" only matters
// for the physical reading of th as an axis misalignment).

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace mpcal::estimators {

inline constexpr int kNumParams = 9;
using ParamVector = Eigen::Matrix<double, kNumParams, 1>;
using ParamMatrix = Eigen::Matrix<double, kNumParams, kNumParams>;
using ParamRow = Eigen::Matrix<double, 1, kNumParams>;
// d(a 3-vector)/d xi: the Jacobian of the forward model (l) or of the inverse (x).
using ParamJacobian = Eigen::Matrix<double, 3, kNumParams>;

// Index of each parameter in xi.
enum Param : int {
  kSfX = 0,
  kSfY,
  kSfZ,
  kBiasX,
  kBiasY,
  kBiasZ,
  kThetaYz,
  kThetaZy,
  kThetaZx,
};

// "sf_x", "b_y", "theta_zx", ... for messages and tables.
std::string_view ParamName(int index);

// The model's invariant, checked once, at construction: every entry of xi finite and
// every diagonal entry 1 + SF_j of T positive. T is lower triangular, det T =
// prod (1 + SF_j), so T is then invertible, and its axes are not flipped (a reading
// of the opposite sign is a wiring convention, not a calibration error). Every
// CalibrationModel in mpcal satisfies it, so no user of one checks it again.
class CalibrationModel {
 public:
  // The ideal sensor: T = I, b = 0.
  CalibrationModel() : xi_(ParamVector::Zero()) {}
  // Throws std::invalid_argument naming the first parameter that breaks the
  // invariant ("sf_y = -1: 1 + sf_y must be > 0 (T invertible, axis not flipped)").
  explicit CalibrationModel(const ParamVector& xi);
  static CalibrationModel FromParts(const Eigen::Vector3d& scale_factor,
                                    const Eigen::Vector3d& bias,
                                    const Eigen::Vector3d& theta_rad);
  // Whether xi satisfies the invariant: the same rule as the constructor, for code
  // that must not throw (an iterate of a solver that left the model's domain).
  static bool Admits(const ParamVector& xi);

  const ParamVector& xi() const { return xi_; }
  bool operator==(const CalibrationModel& other) const { return xi_ == other.xi_; }
  Eigen::Vector3d scale_factor() const { return xi_.segment<3>(kSfX); }
  Eigen::Vector3d bias() const { return xi_.segment<3>(kBiasX); }
  Eigen::Vector3d theta_rad() const { return xi_.segment<3>(kThetaYz); }

  // T(xi) of Eq. (4), lower triangular.
  Eigen::Matrix3d T() const;

  // l = T x + b                                                            (4)
  Eigen::Vector3d Forward(const Eigen::Vector3d& x) const;
  // x = T^-1 (l - b), by forward substitution (T is lower triangular).
  Eigen::Vector3d Inverse(const Eigen::Vector3d& l) const;

  // d l / d xi at fixed input x (3 x 9). Columns: SF_j -> x_j e_j; b_j -> e_j;
  // th_yz -> -x_x e_y; th_zy -> x_x e_z; th_zx -> -x_y e_z.
  ParamJacobian ForwardJacobian(const Eigen::Vector3d& x) const;
  // d x / d l = T^-1 (3 x 3), independent of l.
  Eigen::Matrix3d InverseJacobianObservation() const;
  // d x / d xi at fixed reading l (3 x 9): differentiating T x + b = l gives
  // T dx + (dl/dxi at x) dxi = 0, so dx/dxi = -T^-1 ForwardJacobian(x).
  ParamJacobian InverseJacobianParams(const Eigen::Vector3d& l) const;

 private:
  ParamVector xi_;
};

// The condition equation of the multi-position method [Paper, Eq. (5)],
// linearised at (l, xi) for the Gauss-Helmert iteration [Paper, Eq. (7)]:
//
//   F(l, xi) = |T(xi)^-1 (l - b)|^2 - K^2 = 0                               (5)
//   A = dF/dxi = 2 x^T dx/dxi (1 x 9),   B = dF/dl = 2 x^T T^-1 (1 x 3)
//
//   K   reference magnitude: gravity [m/s^2] or turntable rate [rad/s]
// Valid for a static position with no excitation other than the reference.
struct NormCondition {
  double F = 0.0;
  ParamRow A = ParamRow::Zero();
  Eigen::RowVector3d B = Eigen::RowVector3d::Zero();
};
NormCondition LinearizeNormCondition(const CalibrationModel& model,
                                     const Eigen::Vector3d& l, double K);

// The same for many readings at one model: T^-1 is formed once, so that each
// reading costs multiplications only (the Gauss-Helmert loop's hot path, hence
// inline).
class NormConditionLinearizer {
 public:
  NormConditionLinearizer(const CalibrationModel& model, double K);

  NormCondition operator()(const Eigen::Vector3d& l) const {
    const Eigen::Vector3d x = t_inverse_ * (l - bias_);
    // y = T^-T x, so that B = 2 x^T T^-1 = 2 y^T and A = -B ForwardJacobian(x),
    // written out from the sparsity of ForwardJacobian (see its comment).
    const Eigen::Vector3d y = t_inverse_.transpose() * x;
    NormCondition c;
    c.F = x.squaredNorm() - k_squared_;  // (5)
    c.B = 2.0 * y.transpose();
    for (int axis = 0; axis < 3; ++axis) {
      c.A[kSfX + axis] = -c.B[axis] * x[axis];
      c.A[kBiasX + axis] = -c.B[axis];
    }
    c.A[kThetaYz] = c.B[1] * x[0];
    c.A[kThetaZy] = -c.B[2] * x[0];
    c.A[kThetaZx] = c.B[2] * x[1];
    return c;
  }

 private:
  Eigen::Matrix3d t_inverse_;  // T^-1, lower triangular
  Eigen::Vector3d bias_;
  double k_squared_;
};

}  // namespace mpcal::estimators
