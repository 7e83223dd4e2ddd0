// SPDX-License-Identifier: BSD-3-Clause
// The Earth's rate in the integration fit (gyro_integration.h (EARTH)): noise-free
// recovery with one chain and with two, the heading's Jacobian against central
// differences, and the requests it refuses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "estimators/base/units.h"
#include "estimators/gyro/gyro_integration.h"
#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/nonlinear_least_squares.h"
#include "sim/log_generator.h"
#include "tests/estimators/gyro/imu_truth.h"

namespace mpcal::estimators {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kLatitude = 0.8377580409572781;  // 48 deg

// A handheld IMU calibration at latitude 48 deg, noise-free: 30 s static, 12 poses
// of 2 s, 2 s moves with wobble and a random twist, +-10 % jitter, 100 Hz.
IntegrationData EarthData(std::uint64_t seed = 21) {
  sim::LogOptions o;
  o.accelerometer.model = AccelTruth();
  o.gyroscope.model = GyroTruth().paper();
  o.gyroscope_rotation_rad = GyroTruth().rho_rad();
  o.positions = sim::MakePositionSet("fibonacci:12");
  o.samples_per_position = 200;
  o.sample_rate_hz = 100.0;
  o.motion = {.initial_static_s = 30.0,
              .motion_s = 2.0,
              .handheld_rad = DegToRad(5.0),
              .twist_rad = DegToRad(45.0),
              .timestamp_jitter = 0.1};
  o.misfits.latitude_rad = kLatitude;
  const sim::SyntheticLog log = sim::GenerateLog(o, seed);
  // Noise-free data still need a positive weight: any sigma gives the same fit.
  return IntegrationDataFromIntervals(log.t, log.accelerometer, log.gyroscope,
                                      sim::RestRanges(log), 0.01, 1e-4);
}

IntegrationOptions WithLatitude() {
  return {.bias = GyroBiasSource::kAllRests, .latitude_rad = kLatitude, .solver = {}};
}

double MaxError(const GyroParamVector& a, const GyroParamVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Noise-free, with the Earth's rate modelled: the truth to the integration error
// (1e-6, as without it in gyro_integration_test), each rest's corrected mean equal to
// the fitted Earth's rate to that error, and |w_e,k| = W exactly. Left unmodelled, the
// same log misses the truth by 1e-5 or more: the Earth's rate is 7.3e-5 rad/s
// against biases of ~5e-3, and it moves the fit beyond the integration error.
TEST(CalibrateGyroByIntegrationWithEarthRate, RecoversTheTruthWithoutNoise) {
  for (const bool second_chain : {false, true}) {
    IntegrationData data = EarthData();
    if (second_chain) data.motions[5].left_out = true;
    const GyroEstimate e =
        CalibrateGyroByIntegration(data, AccelTruth(), kGravity, WithLatitude());
    ASSERT_TRUE(e.ok()) << e.message;
    EXPECT_EQ(e.heading_rad.size(), second_chain ? 2u : 1u);
    const double error = MaxError(e.xi, GyroTruth().xi());
    std::printf("chains %zu: max |xi - truth| = %.3g, sigma0^2 %.3g\n",
                e.heading_rad.size(), error, e.variance_factor);
    EXPECT_LT(error, 1e-6);
    ASSERT_EQ(e.earth_rate.size(), data.poses.size());
    const GyroFrameModel model(e.xi);
    for (std::size_t k = 0; k < data.poses.size(); ++k) {
      EXPECT_NEAR(e.earth_rate[k].norm(), kEarthRateRadPerS, 1e-15);
      EXPECT_LT((model.Inverse(data.poses[k].gyroscope_mean) - e.earth_rate[k]).norm(),
                1e-8)
          << "pose " << k;
    }
  }
  const GyroEstimate without =
      CalibrateGyroByIntegration(EarthData(), AccelTruth(), kGravity,
                                 {.bias = GyroBiasSource::kAllRests, .solver = {}});
  ASSERT_TRUE(without.ok()) << without.message;
  EXPECT_GT(MaxError(without.xi, GyroTruth().xi()), 1e-5);
}

// Columns 12 + c (the headings) and the twelve against central differences, at a
// point off the truth. The heading's columns are exact but for the carried n_k's own
// change (of order W dt against the rows', gyro_integration.h), so they hold to 1e-6
// of their norm as the others do.
TEST(EvaluateIntegrationResidualsWithEarthRate, JacobianMatchesCentralDifferences) {
  IntegrationData data = EarthData();
  data.motions[7].left_out = true;
  const IntegrationOptions options = WithLatitude();
  GyroParamVector at = GyroTruth().xi();
  at.array() += 0.003;
  const std::vector<double> headings = {0.7, -2.1};
  const GyroFrameModel weight_at(at);
  const IntegrationResiduals r = EvaluateIntegrationResiduals(
      data, AccelTruth(), kGravity, GyroFrameModel(at), weight_at, options, headings);
  ASSERT_EQ(r.jacobian.cols(), kNumGyroParams + 2);
  Eigen::VectorXd x(kNumGyroParams + 2);
  x << at, headings[0], headings[1];
  const ResidualFunction f = [&](const Eigen::VectorXd& y, Eigen::VectorXd& out) {
    out = EvaluateIntegrationResiduals(data, AccelTruth(), kGravity,
                                       GyroFrameModel(GyroParamVector(y.head(12))),
                                       weight_at, options, {y[12], y[13]})
              .residual;
  };
  const Eigen::MatrixXd fd =
      CentralDifferenceJacobian(f, x, static_cast<int>(r.residual.size()));
  for (int j = 0; j < kNumGyroParams + 2; ++j) {
    const double scale = std::max(1.0, r.jacobian.col(j).norm());
    EXPECT_LT((fd.col(j) - r.jacobian.col(j)).norm(), 1e-6 * scale) << "column " << j;
  }
  EXPECT_GT(r.jacobian.col(kNumGyroParams).norm(), 0.0);
}

TEST(ValidateIntegrationDataWithEarthRate, RefusesWhatTheHeadingsCannotBeFittedFrom) {
  const IntegrationData data = EarthData();
  for (const GyroBiasSource bias :
       {GyroBiasSource::kInitialRest, GyroBiasSource::kInitialRestObserved}) {
    EXPECT_THROW(
        ValidateIntegrationData(data, AccelTruth(), kGravity,
                                {.bias = bias, .latitude_rad = kLatitude, .solver = {}}),
        std::invalid_argument);
  }
  for (const double latitude : {1.6, -1.6, std::nan("")}) {
    EXPECT_THROW(
        ValidateIntegrationData(
            data, AccelTruth(), kGravity,
            {.bias = GyroBiasSource::kAllRests, .latitude_rad = latitude, .solver = {}}),
        std::invalid_argument);
  }
  const GyroFrameModel at = GyroTruth();
  EXPECT_THROW(EvaluateIntegrationResiduals(data, AccelTruth(), kGravity, at, at,
                                            WithLatitude(), {}),
               std::invalid_argument);
  EXPECT_THROW(EvaluateIntegrationResiduals(
                   data, AccelTruth(), kGravity, at, at,
                   {.bias = GyroBiasSource::kAllRests, .solver = {}}, {0.0}),
               std::invalid_argument);
  EXPECT_EQ(IntegrationChains(data), 1);
}

}  // namespace
}  // namespace mpcal::estimators
