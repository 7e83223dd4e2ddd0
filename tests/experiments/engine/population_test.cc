// SPDX-License-Identifier: BSD-3-Clause
// The population's draws (population.h): a pure function of (seed, trial), fixed
// parameters exactly at their mean, one parameter's draw independent of whether the
// others are drawn, and the sample moments those of N(mean, sd^2).
#include "experiments/engine/population.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mpcal::experiments {
namespace {

estimators::ParamVector Mean() {
  estimators::ParamVector m;
  m << 0, 1e-3, -2e-3, -1e-2, 0, 0.02, 8.7e-4, 0, -3e-4;
  return m;
}

TEST(Population, DrawsArePureAndFixedParametersStay) {
  estimators::ParamVector sd = estimators::ParamVector::Zero();
  sd[estimators::kBiasX] = 1e-2;
  const auto kind = sim::SensorKind::kAccelerometer;
  const estimators::ParamVector a = DrawTruth(Mean(), sd, kind, 7, 11);
  EXPECT_EQ(a, DrawTruth(Mean(), sd, kind, 7, 11));
  EXPECT_NE(a, DrawTruth(Mean(), sd, kind, 7, 12));
  EXPECT_NE(a, DrawTruth(Mean(), sd, sim::SensorKind::kGyroscope, 7, 11));
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (j != estimators::kBiasX) {
      EXPECT_EQ(a[j], Mean()[j]) << j;
    }
  }
  // Drawing SF_y too leaves b_x's draw as it was.
  sd[estimators::kSfY] = 1e-3;
  EXPECT_EQ(DrawTruth(Mean(), sd, kind, 7, 11)[estimators::kBiasX],
            a[estimators::kBiasX]);
}

// Over M = 20000 trials the sample mean of each parameter is within 5 standard
// errors (sd / sqrt(M)) of its mean and the sample SD within 5 of its standard
// error (~ sd / sqrt(2M)); neighbouring parameters are uncorrelated (|r| within 5 /
// sqrt(M)). Seed fixed.
TEST(Population, SampleMomentsAreTheDistribution) {
  const estimators::ParamVector sd = estimators::ParamVector::LinSpaced(1e-3, 9e-3);
  constexpr int kTrials = 20000;
  estimators::ParamVector sum = estimators::ParamVector::Zero();
  estimators::ParamVector sum2 = estimators::ParamVector::Zero();
  double cross = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    const estimators::ParamVector z =
        (DrawTruth(Mean(), sd, sim::SensorKind::kGyroscope, 3, t) - Mean())
            .cwiseQuotient(sd);
    sum += z;
    sum2 += z.cwiseAbs2();
    cross += z[0] * z[1];
  }
  const double m = kTrials;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    EXPECT_LT(std::abs(sum[j] / m), 5.0 / std::sqrt(m)) << j;
    EXPECT_LT(std::abs(std::sqrt(sum2[j] / m) - 1.0), 5.0 / std::sqrt(2.0 * m)) << j;
  }
  EXPECT_LT(std::abs(cross / m), 5.0 / std::sqrt(m));
}

}  // namespace
}  // namespace mpcal::experiments
