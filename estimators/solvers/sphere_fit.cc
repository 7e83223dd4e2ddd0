// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/solvers/sphere_fit.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace mpcal::estimators {

void SphereFit::Add(const Eigen::Vector3d& p) {
  const Eigen::Vector4d row(2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z(), -1.0);  // (S)
  normal_.noalias() += row * row.transpose();
  rhs_ += row * p.squaredNorm();
}

SphereFit::Sphere SphereFit::Solve() const {
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(normal_);
  const Eigen::Vector4d solution = ldlt.solve(rhs_);
  Sphere sphere;
  sphere.determined = ldlt.info() == Eigen::Success && ldlt.isPositive() &&
                      ldlt.vectorD().minCoeff() > 1e-12 * ldlt.vectorD().maxCoeff() &&
                      solution.allFinite();
  if (!sphere.determined) return sphere;
  sphere.center = solution.head<3>();
  const double radius2 = sphere.center.squaredNorm() - solution[3];  // d = |c|^2 - R^2
  if (radius2 > 0.0) sphere.radius = std::sqrt(radius2);
  return sphere;
}

}  // namespace mpcal::estimators
