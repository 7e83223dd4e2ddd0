#include <gtest/gtest.h>

#include "estimators/method.h"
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
