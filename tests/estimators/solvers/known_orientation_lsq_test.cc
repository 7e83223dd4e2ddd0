// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "estimators/solvers/method.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

// Exact data: the residual is rounding of readings ~10 (~2e-15) amplified by the
// condition of the 9 x 9 normal matrix (~10 after scaling); 1e-12 is a wide bound.
void ExpectRecovers(const CalibrationModel& truth,
                    const std::vector<Eigen::Vector3d>& dirs) {
  const auto obs = NoiseFreeObservations(truth, dirs, kGravity);
  const Estimate e = SolveKnownOrientationLsq(obs, kGravity);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_GT(truth.theta_rad().cwiseAbs().minCoeff(), 1e-4);  // not vacuous
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(e.xi[j], truth.xi()[j], 1e-12) << ParamName(j);
  }
  EXPECT_TRUE(e.estimated.all());
}

TEST(KnownOrientationLsq, RecoversAllParametersExactly) {
  ExpectRecovers(Table1Accelerometer(), Cube26Directions());
  ExpectRecovers(LargeErrorAccelerometer(), Cube26Directions());
}

// The six faces alone determine all nine: the z-row regressors [K d_z, 1, K d_x,
// -K d_y] are independent over +-x, +-y, +-z (the paper measures >= 9 positions).
TEST(KnownOrientationLsq, SixFacesSuffice) {
  ExpectRecovers(LargeErrorAccelerometer(), FaceDirections());
}

// The engine's trials ask for the variances only (monte_carlo.cc): the same fit, to
// the bit, without the full inverse; and so through Calibrate, as the engine calls
// it. Noisy Table 1 trials on cube26, the six faces and a singular design.
void ExpectLsqVariancesOnlyAsFull(const std::vector<StaticObservation>& obs,
                                  const std::string& what) {
  const CovarianceOutput variances = CovarianceOutput::kVariances;
  const Estimate full = SolveKnownOrientationLsq(obs, kGravity);
  ExpectVariancesOnlyAsFull(full, SolveKnownOrientationLsq(obs, kGravity, variances),
                            what);
  ExpectVariancesOnlyAsFull(
      full,
      Calibrate(Method::kKnownOrientationLsq, obs, kGravity, {.covariance = variances}),
      what + ", by Calibrate");
}

TEST(KnownOrientationLsq, VariancesOnlyAreTheFullFitsDiagonal) {
  for (std::uint64_t t = 0; t < 20; ++t) {
    ExpectLsqVariancesOnlyAsFull(NoisyTable1Trial(/*seed=*/5, t),
                                 "trial " + std::to_string(t));
  }
  ExpectLsqVariancesOnlyAsFull(
      NoiseFreeObservations(LargeErrorAccelerometer(), FaceDirections(), kGravity),
      "faces");
  ExpectLsqVariancesOnlyAsFull(
      NoiseFreeObservations(Table1Accelerometer(), EquatorDirections(12), kGravity),
      "coplanar");
}

TEST(KnownOrientationLsq, CoplanarDirectionsAreSingular) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), EquatorDirections(12), kGravity);
  const Estimate e = SolveKnownOrientationLsq(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign) << e.message;
  EXPECT_TRUE(e.xi.allFinite());
}

TEST(KnownOrientationLsq, RejectsNonFiniteReading) {
  auto obs = NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  obs[5].mean.y() = std::numeric_limits<double>::quiet_NaN();
  const Estimate e = SolveKnownOrientationLsq(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("position 5"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace mpcal::estimators::testing
