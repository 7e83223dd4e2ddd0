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

// The squared-norm interval is the root's test exactly: its ends pass | sqrt(n2) - 1 |
// <= kUnitVectorTolerance and the doubles just outside fail it (the root is monotone,
// so nothing between them fails); vectors whose squared norm is an end or its outer
// neighbour, along one axis and spread over three, get the same answer both ways, as
// do the infinite and NaN components the interval turns away.
TEST(UnitVectorTest, SquaredNormIntervalIsTheRootsTest) {
  const auto by_root = [](double n2) {
    return std::abs(std::sqrt(n2) - 1.0) <= kUnitVectorTolerance;
  };
  const double below = std::nextafter(kUnitSquaredNormMin, 0.0);
  const double above = std::nextafter(kUnitSquaredNormMax, 2.0);
  EXPECT_TRUE(by_root(kUnitSquaredNormMin));
  EXPECT_TRUE(by_root(kUnitSquaredNormMax));
  EXPECT_FALSE(by_root(below));
  EXPECT_FALSE(by_root(above));
  for (const double n2 : {kUnitSquaredNormMin, kUnitSquaredNormMax, below, above}) {
    // x^2 rounds to n2 for x = sqrt(n2) only approximately, so build the vector from
    // the components and compare with the root of its own squared norm.
    for (const Eigen::Vector3d& u :
         {Eigen::Vector3d(std::sqrt(n2), 0, 0),
          Eigen::Vector3d(std::sqrt(n2 / 3), -std::sqrt(n2 / 3), std::sqrt(n2 / 3))}) {
      EXPECT_EQ(IsUnitVector(u), by_root(u.squaredNorm())) << VectorText(u);
      EXPECT_EQ(IsUnitVector(u),
                u.allFinite() && std::abs(u.norm() - 1.0) <= kUnitVectorTolerance)
          << VectorText(u);
    }
  }
  const double big = std::numeric_limits<double>::max();
  EXPECT_FALSE(IsUnitVector(Eigen::Vector3d(big, big, 0)));  // |u|^2 overflows
  EXPECT_FALSE(
      IsUnitVector(Eigen::Vector3d(-std::numeric_limits<double>::infinity(), 0, 0)));
  EXPECT_FALSE(
      IsUnitVector(Eigen::Vector3d(0, std::numeric_limits<double>::quiet_NaN(), 1)));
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
