// SPDX-License-Identifier: BSD-3-Clause
// Fixture angles, cube feature names and the visiting order of a set of positions.
#include "estimators/design/fixture_pose.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "estimators/base/units.h"
#include "sim/position_set.h"

namespace mpcal::estimators {
namespace {

// A few ulps of sin/cos/atan2 on unit vectors: 1e-15 bounds them with room.
constexpr double kRounding = 1e-14;

TEST(FixtureAnglesOf, RoundTripsEveryDirectionOfAFixedSample) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d u =
        Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const FixtureAngles a = FixtureAnglesOf(u);
    EXPECT_LE(std::abs(a.pitch_rad), DegToRad(90.0) + kRounding);
    EXPECT_LE(std::abs(a.roll_rad), DegToRad(180.0) + kRounding);
    EXPECT_LT((ReferenceDirectionOf(a) - u).norm(), kRounding) << u.transpose();
  }
}

TEST(FixtureAnglesOf, GivesTheAnglesOfTheCubeFaces) {
  const auto expect = [](Eigen::Vector3d u, double roll_deg, double pitch_deg) {
    const FixtureAngles a = FixtureAnglesOf(u);
    EXPECT_NEAR(RadToDeg(a.roll_rad), roll_deg, 1e-12) << u.transpose();
    EXPECT_NEAR(RadToDeg(a.pitch_rad), pitch_deg, 1e-12) << u.transpose();
  };
  expect({0, 0, 1}, 0, 0);     // level
  expect({0, 0, -1}, 180, 0);  // upside down
  expect({0, 1, 0}, 90, 0);
  expect({0, -1, 0}, -90, 0);
  expect({-1, 0, 0}, 0, 90);  // roll is free at +-90 deg of pitch: 0
  expect({1, 0, 0}, 0, -90);
  expect({0, 0, 5}, 0, 0);  // not normalised
}

TEST(FixtureAnglesOf, RefusesAZeroOrNonFiniteDirection) {
  EXPECT_THROW(FixtureAnglesOf(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(FixtureAnglesOf(Eigen::Vector3d(NAN, 0, 1)), std::invalid_argument);
}

TEST(CubeFeatureName, NamesEveryPositionOfCube26AndNothingElse) {
  const sim::PositionSet cube = sim::MakePositionSet("cube26");
  std::set<std::string> names;
  for (const Eigen::Vector3d& u : cube.directions) names.insert(CubeFeatureName(u));
  EXPECT_EQ(names.size(), 26u);
  EXPECT_EQ(CubeFeatureName(cube.directions[0]), "face +x");
  EXPECT_EQ(CubeFeatureName(Eigen::Vector3d(1, -1, 0).normalized()), "edge +x-y");
  EXPECT_EQ(CubeFeatureName(Eigen::Vector3d(-1, 1, -1).normalized()), "corner -x+y-z");
  EXPECT_EQ(CubeFeatureName(Eigen::Vector3d(0, 0, -2)), "face -z");
  EXPECT_EQ(CubeFeatureName(Eigen::Vector3d(1, 2, 0).normalized()), "");
  EXPECT_EQ(CubeFeatureName(Eigen::Vector3d(1, 1, 2).normalized()), "");
}

bool IsPermutation(std::vector<int> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  return order == identity;
}

TEST(NearestNeighbourOrder, StartsLevelVisitsEachOnceAndTurnsLessThanTheListedOrder) {
  for (const char* spec : {"cube26", "cube14", "fibonacci:14", "random:20"}) {
    const std::vector<Eigen::Vector3d> u = sim::MakePositionSet(spec).directions;
    const std::vector<int> order = NearestNeighbourOrder(u);
    ASSERT_TRUE(IsPermutation(order, u.size())) << spec;
    for (const Eigen::Vector3d& v : u) EXPECT_GE(u[order[0]].z(), v.z()) << spec;
    std::vector<int> listed(u.size());
    std::iota(listed.begin(), listed.end(), 0);
    EXPECT_LT(TotalTurnRad(u, order), TotalTurnRad(u, listed)) << spec;
  }
}

TEST(NearestNeighbourOrder, TakesTheNearestNextPosition) {
  // Level, then 10 deg, then 100 deg from level, listed far first.
  const std::vector<Eigen::Vector3d> u = {
      ReferenceDirectionOf({.roll_rad = DegToRad(100.0), .pitch_rad = 0.0}),
      ReferenceDirectionOf({.roll_rad = DegToRad(10.0), .pitch_rad = 0.0}),
      Eigen::Vector3d::UnitZ()};
  EXPECT_EQ(NearestNeighbourOrder(u), (std::vector<int>{2, 1, 0}));
  EXPECT_NEAR(TotalTurnRad(u, NearestNeighbourOrder(u)), DegToRad(100.0), kRounding);
  EXPECT_TRUE(NearestNeighbourOrder(std::vector<Eigen::Vector3d>{}).empty());
}

}  // namespace
}  // namespace mpcal::estimators
