#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "estimators/method.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators {
namespace {

using testing::Cube26Directions;
using testing::FaceDirections;
using testing::kGravity;
using testing::NoiseFreeObservations;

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
  ExpectRecovers(testing::Table1Accelerometer(), Cube26Directions());
  ExpectRecovers(testing::LargeErrorAccelerometer(), Cube26Directions());
}

// The six faces alone determine all nine: the z-row regressors [K d_z, 1, K d_x,
// -K d_y] are independent over +-x, +-y, +-z (the paper measures >= 9 positions).
TEST(KnownOrientationLsq, SixFacesSuffice) {
  ExpectRecovers(testing::LargeErrorAccelerometer(), FaceDirections());
}

TEST(KnownOrientationLsq, CoplanarDirectionsAreSingular) {
  std::vector<Eigen::Vector3d> equator;
  for (int k = 0; k < 12; ++k) {
    const double a = 2 * std::numbers::pi * k / 12;
    equator.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  const auto obs =
      NoiseFreeObservations(testing::Table1Accelerometer(), equator, kGravity);
  const Estimate e = SolveKnownOrientationLsq(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign) << e.message;
  EXPECT_TRUE(e.xi.allFinite());
}

TEST(KnownOrientationLsq, RejectsNonFiniteReading) {
  auto obs =
      NoiseFreeObservations(testing::Table1Accelerometer(), Cube26Directions(), kGravity);
  obs[5].mean.y() = std::numeric_limits<double>::quiet_NaN();
  const Estimate e = SolveKnownOrientationLsq(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("position 5"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace mpcal::estimators
