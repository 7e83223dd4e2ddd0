// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/so3.h"

#include <cmath>

namespace mpcal::estimators {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d k;
  k << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return k;
}

Eigen::Quaterniond RotationExp(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q;
  q.w() = std::cos(0.5 * angle);
  q.vec() = (std::sin(0.5 * angle) / angle) * v;
  return q;
}

Eigen::Vector3d RotationLog(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd angle_axis(q);
  return angle_axis.angle() * angle_axis.axis();
}

Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const double half_sine = std::sin(0.5 * a);
  const double c1 = a == 0.0 ? 0.5 : 2.0 * half_sine * half_sine / (a * a);
  const double a2 = a * a;
  const double c2 =
      a < 1e-3 ? 1.0 / 6.0 - a2 / 120.0 + a2 * a2 / 5040.0 : (a - std::sin(a)) / (a2 * a);
  const Eigen::Matrix3d k = Skew(phi);
  return Eigen::Matrix3d::Identity() - c1 * k + c2 * (k * k);
}

}  // namespace mpcal::estimators
