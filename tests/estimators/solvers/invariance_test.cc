// SPDX-License-Identifier: BSD-3-Clause
// Properties of the estimators that hold for any data: the order of the positions
// does not matter, and the norm methods never look at the directions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>

#include "estimators/solvers/method.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

// Permuting the positions only reorders floating-point sums: the estimates agree
// to rounding (~1e-15 relative to each parameter's scale, amplified by the normal
// matrix's scaled condition ~1e2; 1e-11 of the CRLB-sized error is far below it).
TEST(Invariance, EstimateDoesNotDependOnThePositionOrder) {
  std::mt19937_64 rng(5);
  for (std::uint64_t trial = 0; trial < 5; ++trial) {
    const auto obs = NoisyTable1Trial(3, trial);
    auto shuffled = obs;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    for (Method m : {Method::kNorm, Method::kKnownOrientationLsq, Method::kSixPosition}) {
      const Estimate a = Calibrate(m, obs, kGravity),
                     b = Calibrate(m, shuffled, kGravity);
      ASSERT_TRUE(a.ok() && b.ok()) << a.message << b.message;
      for (int j = 0; j < kNumParams; ++j) {
        const double scale = (j >= kBiasX && j <= kBiasZ) ? kGravity : 1.0;
        EXPECT_NEAR(a.xi[j], b.xi[j], 1e-13 * scale)
            << MethodName(m) << " " << ParamName(j);
      }
    }
  }
}

// MPM never reads the directions: wrong directions, or none, give the same bits.
TEST(Invariance, NormMethodIgnoresTheDirections) {
  auto obs = NoisyTable1Trial(3, 0);
  const Estimate reference = SolveGaussHelmertNorm(obs, kGravity);
  for (StaticObservation& o : obs) o.direction = -*o.direction;
  EXPECT_EQ(SolveGaussHelmertNorm(obs, kGravity).xi, reference.xi);
  for (StaticObservation& o : obs) o.direction.reset();
  EXPECT_EQ(SolveGaussHelmertNorm(obs, kGravity).xi, reference.xi);
}

// Rotating the whole position set changes the data but not what MPM recovers: on
// exact data the truth, for any rotation (tolerance as in gauss_helmert_test).
// With known orientation, forgetting to rotate the nominal directions breaks MSPM.
TEST(Invariance, NormMethodRecoversTheTruthForARotatedPositionSet) {
  const CalibrationModel truth = LargeErrorAccelerometer();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> z(0.0, 1.0);  // test data only
  for (int k = 0; k < 10; ++k) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(z(rng), z(rng), z(rng), z(rng)).normalized();
    std::vector<Eigen::Vector3d> rotated;
    for (const Eigen::Vector3d& u : Cube26Directions()) rotated.push_back(q * u);
    auto obs = NoiseFreeObservations(truth, rotated, kGravity);
    const Estimate mpm = SolveGaussHelmertNorm(obs, kGravity);
    ASSERT_TRUE(mpm.ok()) << mpm.message;
    for (int j = 0; j < kNumParams; ++j) {
      const double scale = (j >= kBiasX && j <= kBiasZ) ? kGravity : 1.0;
      EXPECT_NEAR(mpm.xi[j], truth.xi()[j], 1e-12 * scale) << ParamName(j);
    }
    const auto nominal = Cube26Directions();
    for (std::size_t i = 0; i < obs.size(); ++i) obs[i].direction = nominal[i];
    const Estimate mspm = SolveKnownOrientationLsq(obs, kGravity);
    EXPECT_GT((mspm.xi - truth.xi()).cwiseAbs().maxCoeff(), 1e-3);
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
