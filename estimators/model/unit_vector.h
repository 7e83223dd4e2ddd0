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

// Finite and of unit norm within kUnitVectorTolerance. Inline: every solver checks
// each direction, and a call per direction kept the square roots from overlapping.
inline bool IsUnitVector(const Eigen::Vector3d& u) {
  return u.allFinite() && std::abs(u.norm() - 1.0) <= kUnitVectorTolerance;
}

// An orthonormal pair (e1, e2) perpendicular to the unit vector u, built on the axis
// e_k where |u_k| is smallest: e1 = normalize(u x e_k), e2 = u x e1. Then
// |u x e_k|^2 = 1 - u_k^2 >= 2/3, so the pair is well conditioned for every u.
Eigen::Matrix<double, 3, 2> PerpendicularBasis(const Eigen::Vector3d& u);

}  // namespace mpcal::estimators
