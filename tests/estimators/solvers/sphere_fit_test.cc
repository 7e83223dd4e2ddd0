// SPDX-License-Identifier: BSD-3-Clause
// The algebraic sphere fit (estimators/solvers/sphere_fit.h).
#include "estimators/solvers/sphere_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

// Exact points: only rounding is left. The normal equations of a set round the
// sphere with |c| < R have a condition number of order 10, so the centre and radius
// are good to ~1e2 eps R; 1e-12 R leaves a wide margin and still fails on any
// mistake in (S).
TEST(SphereFit, RecoversTheCentreAndRadiusOfExactPoints) {
  const Eigen::Vector3d center(0.3, -0.2, 0.5);
  const double radius = 9.8;
  SphereFit fit;
  for (const Eigen::Vector3d& u : Cube26Directions()) fit.Add(center + radius * u);
  const SphereFit::Sphere sphere = fit.Solve();
  ASSERT_TRUE(sphere.determined);
  EXPECT_LT((sphere.center - center).norm(), 1e-12 * radius);
  ASSERT_TRUE(sphere.radius.has_value());
  EXPECT_NEAR(*sphere.radius, radius, 1e-12 * radius);
}

// A one-sided cap (all points within 45 deg of +z) still determines the sphere: the
// reason the Gauss-Helmert start uses it instead of the mean.
TEST(SphereFit, ACapDeterminesTheSphere) {
  const double radius = 2.0;
  SphereFit fit;
  for (int k = 0; k < 8; ++k) {
    const double azimuth = 2.0 * std::numbers::pi * k / 8.0, polar = (k % 2 ? 0.4 : 0.7);
    fit.Add(radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                     std::sin(polar) * std::sin(azimuth),
                                     std::cos(polar)));
  }
  fit.Add(Eigen::Vector3d(0, 0, radius));
  const SphereFit::Sphere sphere = fit.Solve();
  ASSERT_TRUE(sphere.determined);
  EXPECT_LT(sphere.center.norm(), 1e-12 * radius);
  EXPECT_NEAR(sphere.radius.value_or(0.0), radius, 1e-12 * radius);
}

// Points on one circle (one plane) leave the centre free along the normal; three
// points are too few for (c, d).
TEST(SphereFit, PointsOnOnePlaneOrTooFewDoNotDetermineIt) {
  SphereFit circle;
  for (int k = 0; k < 12; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 12.0;
    circle.Add(Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  }
  EXPECT_FALSE(circle.Solve().determined);
  SphereFit three;
  three.Add(Eigen::Vector3d::UnitX());
  three.Add(Eigen::Vector3d::UnitY());
  three.Add(Eigen::Vector3d::UnitZ());
  EXPECT_FALSE(three.Solve().determined);
}

}  // namespace
}  // namespace mpcal::estimators::testing
