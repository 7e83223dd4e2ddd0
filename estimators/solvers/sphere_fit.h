// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The sphere through points p_i in the least-squares sense of its algebraic form,
// linear in the centre c and d = |c|^2 - R^2:
//
//   |p_i - c|^2 = R^2   <=>   2 p_i^T c - d = |p_i|^2                          (S)
//
// accumulated point by point into the 4 x 4 normal equations (no allocation: the
// Gauss-Helmert iteration's starting point uses it in the trial loop).

#include <Eigen/Core>
#include <optional>

namespace mpcal::estimators {

class SphereFit {
 public:
  struct Sphere {
    // Whether the points determine (c, d): four or more, not all on one plane
    // or circle.
    bool determined = false;
    Eigen::Vector3d center = Eigen::Vector3d::Zero();
    // R = sqrt(|c|^2 - d); none when that is not > 0 (no real sphere).
    std::optional<double> radius;
  };

  void Add(const Eigen::Vector3d& p);
  Sphere Solve() const;

 private:
  Eigen::Matrix4d normal_ = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs_ = Eigen::Vector4d::Zero();
};

}  // namespace mpcal::estimators
