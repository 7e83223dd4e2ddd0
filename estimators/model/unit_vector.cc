// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/unit_vector.h"

#include <Eigen/Geometry>
#include <cmath>

namespace mpcal::estimators {

Eigen::Matrix<double, 3, 2> PerpendicularBasis(const Eigen::Vector3d& u) {
  Eigen::Index smallest = 0;
  u.cwiseAbs().minCoeff(&smallest);
  const Eigen::Vector3d e1 = u.cross(Eigen::Vector3d::Unit(smallest)).normalized();
  Eigen::Matrix<double, 3, 2> basis;
  basis << e1, u.cross(e1);
  return basis;
}

}  // namespace mpcal::estimators
