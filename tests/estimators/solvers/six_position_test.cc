// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include "estimators/solvers/method.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

// SPM is exact for SF and b even with non-orthogonality: in Eq. (4) the reading
// along axis i at +-K e_i is +-K(1 + SF_i) + b_i, whatever th. Rounding of two
// readings of ~10 in a difference: ~1e-15; allow 1e-13 (absolute, SF and m/s^2).
TEST(SixPosition, RecoversScaleAndBiasExactly) {
  for (const CalibrationModel& truth :
       {Table1Accelerometer(), LargeErrorAccelerometer()}) {
    const auto obs = NoiseFreeObservations(truth, Cube26Directions(), kGravity);
    const Estimate e = SolveSixPosition(obs, kGravity);
    ASSERT_TRUE(e.ok()) << e.message;
    ASSERT_GT(truth.scale_factor().cwiseAbs().minCoeff(), 1e-4);  // not vacuous
    for (int j = kSfX; j <= kBiasZ; ++j) {
      EXPECT_NEAR(e.xi[j], truth.xi()[j], 1e-13) << ParamName(j);
      EXPECT_TRUE(e.estimated[j]);
    }
    for (int j = kThetaYz; j <= kThetaZx; ++j) {
      EXPECT_EQ(e.xi[j], 0.0);
      EXPECT_FALSE(e.estimated[j]);
    }
  }
}

// var(b_i) = (v+ + v-)/4 and var(SF_i) = (v+ + v-)/(4 K^2) for the half sum and the
// half difference of two independent means of variance v = sigma^2/N.
TEST(SixPosition, CovarianceIsTheLawOfTheTwoMeans) {
  const auto obs = NoiseFreeObservations(Table1Accelerometer(), FaceDirections(),
                                         kGravity, /*sigma=*/0.05, /*samples=*/400);
  const Estimate e = SolveSixPosition(obs, kGravity);
  ASSERT_TRUE(e.ok());
  const double v = 0.05 * 0.05 / 400;
  EXPECT_DOUBLE_EQ(e.covariance(kBiasY, kBiasY), v / 2);
  EXPECT_DOUBLE_EQ(e.covariance(kSfZ, kSfZ), v / (2 * kGravity * kGravity));
  EXPECT_DOUBLE_EQ(e.covariance(kSfZ, kBiasZ), 0.0);
}

// A face visited twice (a turntable turning both ways) enters as the
// inverse-variance weighted mean of its readings: with variances v and 3 v at +x,
// l+ = (3 a + b) / 4 and var(l+) = 3 v / 4. The readings are exact in binary.
TEST(SixPosition, PoolsEveryObservationOfAFace) {
  auto obs = NoiseFreeObservations(CalibrationModel(), FaceDirections(), kGravity,
                                   /*sigma=*/0.05, /*samples=*/400);
  StaticObservation again = obs[0];  // +x
  obs[0].mean.x() = 10.0;
  again.mean.x() = 9.0;
  again.sample_count = 400 / 3;  // v' = 0.05^2 / 133 ~ 3 v
  obs.push_back(again);
  const Estimate e = SolveSixPosition(obs, kGravity);
  ASSERT_TRUE(e.ok()) << e.message;
  const double w0 = 1.0 / obs[0].MeanVariance(), w1 = 1.0 / again.MeanVariance();
  const double plus = (w0 * 10.0 + w1 * 9.0) / (w0 + w1);
  EXPECT_DOUBLE_EQ(e.xi[kBiasX], 0.5 * (plus + obs[1].mean.x()));
  const double v_plus = 1.0 / (w0 + w1);
  EXPECT_DOUBLE_EQ(e.covariance(kBiasX, kBiasX), 0.25 * (v_plus + obs[1].MeanVariance()));
}

TEST(SixPosition, MissingFaceIsASingularDesign) {
  auto directions = Cube26Directions();
  directions.erase(directions.begin() + 3);  // -y
  const auto obs = NoiseFreeObservations(Table1Accelerometer(), directions, kGravity);
  const Estimate e = SolveSixPosition(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign);
  EXPECT_NE(e.message.find("-y"), std::string::npos) << e.message;
}

TEST(SixPosition, NeedsKnownDirections) {
  auto obs = NoiseFreeObservations(Table1Accelerometer(), FaceDirections(), kGravity);
  obs[2].direction.reset();
  const Estimate e = SolveSixPosition(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("position 2"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace mpcal::estimators::testing
