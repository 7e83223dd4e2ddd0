// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Unit directions, as every part of mpcal takes them: one tolerance and the helpers
// built on it.

#include <Eigen/Core>
#include <cmath>

namespace mpcal::estimators {

// A direction is a unit vector when | |u| - 1 | <= this; two directions are the same
// (SPM's faces, a position at +-e_k) when |u - v| <= this. 1e-6 admits a direction
// typed with seven significant digits and is far above rounding (~1e-16) and far
// below any difference between distinct positions of a design.
inline constexpr double kUnitVectorTolerance = 1e-6;

// The first and the last double n2 with | sqrt(n2) - 1 | <= kUnitVectorTolerance:
// the square root is correctly rounded and so non-decreasing, and these are the ends
// of the interval where the test holds (unit_vector_test.cc checks them and their
// neighbours against it). Comparing |u|^2 with them is the test without the root.
inline constexpr double kUnitSquaredNormMin = 0x1.ffffbce423b03p-1;
inline constexpr double kUnitSquaredNormMax = 0x1.0000218df05aep+0;

// Finite and of unit norm within kUnitVectorTolerance: | |u| - 1 | <= the tolerance,
// decided on |u|^2 (kUnitSquaredNormMin/Max), which an infinite or NaN component
// makes infinite or NaN, outside the interval. Inline and without a square root:
// every solver checks each direction of every trial.
inline bool IsUnitVector(const Eigen::Vector3d& u) {
  const double n2 = u.squaredNorm();
  return n2 >= kUnitSquaredNormMin && n2 <= kUnitSquaredNormMax;
}

// An orthonormal pair (e1, e2) perpendicular to the unit vector u, built on the axis
// e_k where |u_k| is smallest: e1 = normalize(u x e_k), e2 = u x e1. Then
// |u x e_k|^2 = 1 - u_k^2 >= 2/3, so the pair is well conditioned for every u.
Eigen::Matrix<double, 3, 2> PerpendicularBasis(const Eigen::Vector3d& u);

}  // namespace mpcal::estimators
