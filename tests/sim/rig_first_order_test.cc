// SPDX-License-Identifier: BSD-3-Clause
// The first-order rig prediction's cases; that the simulated rig's mean SF error
// sits on it is tests/experiments/studies/study_tables_test.cc.
#include "sim/rig_first_order.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mpcal::sim {
namespace {

const Eigen::Vector3d kSf(3e-4, -2e-4, 0.0);
constexpr double kRate = 0.5;  // rad/s

TEST(FirstOrderScaleFactorError, IsZeroForTheIdealTable) {
  EXPECT_EQ(FirstOrderScaleFactorError(kSf, {}, kRate), Eigen::Vector3d::Zero());
  EXPECT_FALSE(ShiftsScaleFactors({}));
  EXPECT_FALSE(ShiftsScaleFactors({.pose_sigma_rad = 0.01, .rate_jitter_sigma = 1e-4}));
}

TEST(FirstOrderScaleFactorError, IsTheRateErrorTimesOnePlusTheScaleFactor) {
  const RigErrors rig{.rate_error = 1e-3};
  EXPECT_TRUE(ShiftsScaleFactors(rig));
  const Eigen::Vector3d d = FirstOrderScaleFactorError(kSf, rig, kRate);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(d[a], (1 + kSf[a]) * 1e-3);
  // Turning the other way or both ways changes nothing: e scales every visit's rate.
  EXPECT_EQ(FirstOrderScaleFactorError(kSf, rig, -kRate), d);
  EXPECT_EQ(FirstOrderScaleFactorError(kSf, {.both_directions = true, .rate_error = 1e-3},
                                       kRate),
            d);
}

TEST(FirstOrderScaleFactorError, TheAxialEarthRateOneWayCancelsBothWays) {
  const RigErrors one{.latitude_rad = 0.9};
  EXPECT_TRUE(ShiftsScaleFactors(one));
  const double w = kEarthRateRadPerS * std::sin(0.9) / kRate;
  const Eigen::Vector3d d = FirstOrderScaleFactorError(kSf, one, kRate);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(d[a], (1 + kSf[a]) * w);
  // The table turning the other way sees the axial Earth rate against it.
  EXPECT_EQ(FirstOrderScaleFactorError(kSf, one, -kRate), -d);
  const RigErrors both{.both_directions = true, .latitude_rad = 0.9};
  EXPECT_EQ(FirstOrderScaleFactorError(kSf, both, kRate), Eigen::Vector3d::Zero());
}

TEST(FirstOrderScaleFactorError, RefusesARateOfZeroOrNotFinite) {
  for (const double rate : {0.0, std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(FirstOrderScaleFactorError(kSf, {}, rate), std::invalid_argument);
  }
}

}  // namespace
}  // namespace mpcal::sim
