// SPDX-License-Identifier: BSD-3-Clause
// The Earth's rate modelled (--latitude-deg): on short handheld logs at 48 deg with a
// gyroscope of 0.1 deg/s per sample, where the Earth's 0.0042 deg/s is 0.7 of a
// 3 s rest's noise and its turn over a 2 s move 0.6 of the move's, the fit with the
// rate modelled covers the truth at the nominal rate, its sigma0 is 1, and the
// corrected rests, less the modelled rate, read zero within their noise alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/method.h"
#include "experiments/calibration/gyro_g_sensitivity.h"
#include "experiments/calibration/gyro_rests.h"
#include "experiments/calibration/imu_calibration.h"
#include "sim/log_generator.h"
#include "tests/experiments/calibration/short_handheld_log.h"

namespace mpcal::experiments {
namespace {

using estimators::GyroBiasSource;

constexpr double kEarthLatitudeDeg = 48.0;

ShortLogFit FitAtLatitude(const sim::LogOptions& log, std::uint64_t seed,
                          bool model_earth) {
  return FitShortLog(
      log, seed,
      {.bias = GyroBiasSource::kAllRests,
       .latitude_rad = model_earth ? std::optional<double>(DegToRad(kEarthLatitudeDeg))
                                   : std::nullopt,
       .solver = {.max_iterations = kEarthRateFitSteps}});
}

// 200 seeds. Each parameter inside its 95 % interval: Binomial(200, 0.95), 190
// expected, sd 3.1, at least 178 (4 sd). sigma0^2 is chi-square over
// m - 13 = 22 + 36 - 13 = 45 degrees of freedom divided by them: sd sqrt(2/45) = 0.21
// a log, 0.015 for the mean of 200; |mean - 1| < 0.06 is 4 sd. Rests: under white
// noise a rest fails (REST) with probability <= 1 - 0.9973^3 = 0.8 % (its sd is an
// upper bound), <= 19 of the 2400 expected; at most 37 (4 sd of Poisson(19)).
// Without the Earth's rate the same logs give a larger sigma0^2: each 3 s rest's mean
// is off by up to W / (sigma_g / sqrt(300)) = 0.7 sd on an axis and each move's turn by
// W 2 s / 2.5e-4 rad = 0.6 sd, ~9 of chi-square over 45 degrees of freedom, +0.2;
// asserted above +0.1 (the difference of the two means has an sd of ~0.02).
TEST(GyroEarthRate, ModelledItCoversTheTruthWithSigma0One) {
  constexpr int kSeeds = 200;
  sim::LogOptions log = ShortHandheldLog(12);
  log.misfits.latitude_rad = DegToRad(kEarthLatitudeDeg);
  const estimators::GyroParamVector truth =
      estimators::GyroFrameModel(log.gyroscope.model, log.gyroscope_rotation_rad).xi();
  Eigen::Matrix<int, estimators::kNumGyroParams, 1> inside =
      Eigen::Matrix<int, estimators::kNumGyroParams, 1>::Zero();
  double variance_factor = 0.0, unmodelled_variance_factor = 0.0;
  int rests = 0, reading_zero = 0, g_sensitive = 0;
  double g_chi2 = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const ShortLogFit fit = FitAtLatitude(log, 7000 + seed, true);
    ASSERT_EQ(fit.estimate.heading_rad.size(), 1u);
    variance_factor += fit.estimate.variance_factor / kSeeds;
    for (int j = 0; j < estimators::kNumGyroParams; ++j) {
      const double z = (fit.estimate.xi[j] - truth[j]) / std::sqrt(fit.covariance(j, j));
      inside[j] += std::abs(z) <= 1.96 ? 1 : 0;
    }
    const std::vector<GyroRestTimes> times(fit.data.poses.size());
    for (const GyroRest& r :
         CheckGyroRests(fit.data, times, fit.estimate.xi, fit.covariance,
                        GyroBiasSource::kAllRests, fit.estimate.earth_rate)) {
      ++rests;
      reading_zero += r.reads_zero ? 1 : 0;
    }
    const std::optional<GSensitivityCheck> g =
        CheckGSensitivity(fit.data, fit.accelerometer, fit.estimate);
    ASSERT_TRUE(g.has_value());
    g_chi2 += g->chi2 / kSeeds;
    g_sensitive += g->p_value < 0.05 ? 1 : 0;
    unmodelled_variance_factor +=
        FitAtLatitude(log, 7000 + seed, false).estimate.variance_factor / kSeeds;
  }
  std::printf(
      "mean sigma0^2 %.4f modelled, %.4f not; %d of %d rests read zero; inside "
      "%d..%d of %d\n",
      variance_factor, unmodelled_variance_factor, reading_zero, rests, inside.minCoeff(),
      inside.maxCoeff(), kSeeds);
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    EXPECT_GE(inside[j], 178) << estimators::GyroParamName(j);
  }
  EXPECT_NEAR(variance_factor, 1.0, 0.06);
  EXPECT_GE(reading_zero, rests - 37);
  EXPECT_GT(unmodelled_variance_factor, variance_factor + 0.1);
  // No g-sensitivity in these logs: (GSENS)'s chi2 has mean 9 (sd of the mean of 200
  // sqrt(18 / 200) = 0.3; 4 sd 1.2), and p < 0.05 in Binomial(200, 0.05), 10
  // expected, sd 3.1: at most 22.
  std::printf("g-sensitivity: mean chi2 %.3f over 9; p < 0.05 in %d of %d\n", g_chi2,
              g_sensitive, kSeeds);
  EXPECT_NEAR(g_chi2, 9.0, 1.2);
  EXPECT_LE(g_sensitive, 22);
}

// A gyroscope with g-sensitivity reads G f at rest: 0.05 deg/s per g on the diagonal
// and 0.02 off it (MEMS parts quote 0.01 to 0.1), planted in one log's rest means and
// fitted again. A 3 s rest's mean has an sd of 0.0058 deg/s here, so (GSENS) finds it
// far beyond chance, and G comes back within its noise: the matrix's entries have an
// sd of ~0.003 deg/s per g over 12 rests (0.0058 / sqrt(12) / (1 g of spread)), 4 sd
// = 0.012.
TEST(GyroGSensitivity, FoundWhereTheRestsHaveIt) {
  sim::LogOptions log = ShortHandheldLog(12);
  ShortLogFit fit = FitAtLatitude(log, 11, false);
  const double per_g = DegToRad(1.0) / log.gravity_mps2;  // 1 deg/s per g
  Eigen::Matrix3d g = Eigen::Matrix3d::Constant(0.02 * per_g);
  g.diagonal().setConstant(0.05 * per_g);
  estimators::IntegrationData planted = fit.data;
  for (estimators::StaticPose& pose : planted.poses) {
    pose.gyroscope_mean += g * fit.accelerometer.Inverse(pose.accelerometer_mean);
  }
  const std::optional<GSensitivityCheck> clean =
      CheckGSensitivity(fit.data, fit.accelerometer, fit.estimate);
  const estimators::GyroEstimate refit = estimators::CalibrateGyroByIntegration(
      planted, fit.accelerometer, log.gravity_mps2,
      {.bias = GyroBiasSource::kAllRests, .solver = {}});
  ASSERT_TRUE(refit.ok()) << refit.message;
  const std::optional<GSensitivityCheck> found =
      CheckGSensitivity(planted, fit.accelerometer, refit);
  ASSERT_TRUE(clean && found);
  std::printf("p %.3g clean, %.3g planted; max |G - truth| %.3g deg/s per g\n",
              clean->p_value, found->p_value,
              ((found->matrix - g) / per_g).cwiseAbs().maxCoeff());
  EXPECT_GT(clean->p_value, kGSensitivityP);
  EXPECT_LT(found->p_value, 1e-9);
  EXPECT_LT(((found->matrix - g) / per_g).cwiseAbs().maxCoeff(), 0.012);
}

}  // namespace
}  // namespace mpcal::experiments
