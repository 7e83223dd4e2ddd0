// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/unit_vector.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "estimators/base/number_text.h"

namespace mpcal::estimators {
namespace {

TEST(UnitVectorTest, ToleranceIsInclusiveAndRejectsNonFinite) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  EXPECT_TRUE(IsUnitVector(x));
  EXPECT_TRUE(IsUnitVector(x * (1.0 + 0.5 * kUnitVectorTolerance)));
  EXPECT_FALSE(IsUnitVector(x * (1.0 + 2.0 * kUnitVectorTolerance)));
  EXPECT_FALSE(IsUnitVector(x * (1.0 - 2.0 * kUnitVectorTolerance)));
  EXPECT_FALSE(IsUnitVector(Eigen::Vector3d::Zero()));
  EXPECT_FALSE(
      IsUnitVector(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 1)));
  EXPECT_FALSE(
      IsUnitVector(Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0)));
}

// Orthonormal and right-handed (e1 x e2 = u) to rounding, 1e-15, at the axes, the
// cube's edges and corners, and a direction near each axis.
TEST(UnitVectorTest, PerpendicularBasisIsRightHandedAndOrthonormal) {
  std::vector<Eigen::Vector3d> directions;
  for (int a = 0; a < 3; ++a) {
    for (const double s : {1.0, -1.0}) directions.push_back(s * Eigen::Vector3d::Unit(a));
  }
  directions.push_back(Eigen::Vector3d(1, 1, 0).normalized());
  directions.push_back(Eigen::Vector3d(-1, 1, -1).normalized());
  directions.push_back(Eigen::Vector3d(1e-9, 1e-12, 1).normalized());
  for (const Eigen::Vector3d& u : directions) {
    const Eigen::Matrix<double, 3, 2> b = PerpendicularBasis(u);
    EXPECT_NEAR(b.col(0).norm(), 1.0, 1e-15) << VectorText(u);
    EXPECT_NEAR(b.col(1).norm(), 1.0, 1e-15) << VectorText(u);
    EXPECT_NEAR(b.col(0).dot(b.col(1)), 0.0, 1e-15) << VectorText(u);
    EXPECT_NEAR(b.col(0).dot(u), 0.0, 1e-15) << VectorText(u);
    EXPECT_NEAR((b.col(0).cross(b.col(1)) - u).norm(), 0.0, 1e-15) << VectorText(u);
  }
}

}  // namespace
}  // namespace mpcal::estimators
