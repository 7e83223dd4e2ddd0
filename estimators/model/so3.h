// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Rotation vectors and unit quaternions: the few maps of SO(3) that the gyroscope's
// calibration (estimators/) and the log generator (sim/) share [Sola2018].

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mpcal::estimators {

// [v]x, the matrix of v x (.).
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

// exp of a rotation vector v: (cos(|v|/2), sin(|v|/2) v/|v|).
Eigen::Quaterniond RotationExp(const Eigen::Vector3d& v);

// The rotation vector of q, of norm in [0, pi].
Eigen::Vector3d RotationLog(const Eigen::Quaterniond& q);

// The right Jacobian of SO(3), d/dt exp(phi) = exp(phi) [J_r(phi) phi']x:
//
//   J_r(phi) = I - (1 - cos a)/a^2 [phi]x + (a - sin a)/a^3 [phi]x^2,  a = |phi|
//
// 1 - cos a = 2 sin^2(a/2) (no cancellation); (a - sin a)/a^3 cancels for small a,
// where its series 1/6 - a^2/120 + a^4/5040 is used (the dropped term
// a^6/362880 < 3e-24 at a < 1e-3).
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi);

}  // namespace mpcal::estimators
