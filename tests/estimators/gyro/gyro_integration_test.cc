// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/gyro_integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "estimators/solvers/nonlinear_least_squares.h"
#include "sim/log_generator.h"
#include "tests/estimators/gyro/imu_truth.h"

namespace mpcal::estimators {
namespace {

constexpr double kGravity = 9.80665;

struct ImuSetup {
  double fs = 100.0;
  int poses = 16;
  double dwell_s = 2.0;
};

// A handheld IMU calibration as a user records it: 30 s static, then the poses,
// 2 s moves with wobble and a random twist, +-10 % timestamp jitter.
sim::LogOptions ImuLog(const ImuSetup& setup) {
  sim::LogOptions o;
  o.accelerometer.model = AccelTruth();
  o.gyroscope.model = GyroTruth().paper();
  o.gyroscope_rotation_rad = GyroTruth().rho_rad();
  o.positions = sim::MakePositionSet("fibonacci:" + std::to_string(setup.poses));
  o.samples_per_position = static_cast<int>(std::lround(setup.dwell_s * setup.fs));
  o.sample_rate_hz = setup.fs;
  o.motion = {.initial_static_s = 30.0,
              .motion_s = 2.0,
              .handheld_rad = DegToRad(5.0),
              .twist_rad = DegToRad(45.0),
              .timestamp_jitter = 0.1};
  return o;
}

// The noise-free log of `setup`.
IntegrationData Data(const ImuSetup& setup) {
  const sim::SyntheticLog log = sim::GenerateLog(ImuLog(setup), 21);
  const std::vector<SampleRange> rests = sim::RestRanges(log);
  // Noise-free data still need a positive weight: any sigma gives the same fit.
  return IntegrationDataFromIntervals(log.t, log.accelerometer, log.gyroscope, rests,
                                      0.01, 0.01);
}

double MaxError(const GyroParamVector& a, const GyroParamVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Noise-free: the truth to the integration error, which is fourth order in the
// sample period (rotation_integration_test: 2.4e-6 rad on the worst of such moves
// at 100 Hz, 16 times less per doubling). Measured here: 9e-8 at 100 Hz and 6.5e-9 at
// 200 Hz (and 2.4e-11 at 819.2 Hz when it was run: the order holds); tolerances 10x
// the measured. The 1e-9 of the log path is held at 409.6 Hz (imu_calibration_test).
TEST(CalibrateGyroByIntegration, RecoversTheTruthWithoutNoise) {
  struct Case {
    double fs;
    GyroBiasSource bias;
    double tolerance;
  };
  for (const Case c : {Case{100.0, GyroBiasSource::kInitialRest, 1e-6},
                       Case{100.0, GyroBiasSource::kAllRests, 1e-6},
                       Case{100.0, GyroBiasSource::kInitialRestObserved, 1e-6},
                       Case{200.0, GyroBiasSource::kInitialRest, 1e-7}}) {
    const GyroEstimate e =
        CalibrateGyroByIntegration(Data({.fs = c.fs}), AccelTruth(), kGravity,
                                   IntegrationOptions{.bias = c.bias, .solver = {}});
    ASSERT_TRUE(e.ok()) << e.message;
    const double error = MaxError(e.xi, GyroTruth().xi());
    std::printf("fs %.0f Hz, bias %d: max |xi - truth| = %.3g\n", c.fs,
                static_cast<int>(c.bias), error);
    EXPECT_LT(error, c.tolerance);
  }
  EXPECT_GT(MaxError(GyroParamVector::Zero(), GyroTruth().xi()), 1e-3);  // not the start
}

TEST(EvaluateIntegrationResiduals, JacobianMatchesCentralDifferences) {
  const IntegrationData data = Data({.poses = 12});
  GyroParamVector at = GyroTruth().xi();
  at.array() += 0.003;
  const GyroFrameModel weight_at(at);
  const IntegrationResiduals r = EvaluateIntegrationResiduals(
      data, AccelTruth(), kGravity, GyroFrameModel(at), weight_at);
  // Scaled: the parameters are ~1e-3 to 0.2, so differences in units of 1 (the
  // house step cbrt(eps) max(1, |x|)) on residuals of O(100) are accurate to ~1e-8.
  const ResidualFunction f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    out = EvaluateIntegrationResiduals(data, AccelTruth(), kGravity,
                                       GyroFrameModel(GyroParamVector(x)), weight_at)
              .residual;
  };
  const Eigen::MatrixXd fd =
      CentralDifferenceJacobian(f, at, static_cast<int>(r.residual.size()));
  for (int j = 0; j < kNumGyroParams; ++j) {
    const double scale = std::max(1.0, r.jacobian.col(j).norm());
    EXPECT_LT((fd.col(j) - r.jacobian.col(j)).norm(), 1e-6 * scale) << GyroParamName(j);
  }
}

// Noise-free at the truth every motion's residual is the integration error alone
// (< 1e-6 rad, as for the recovery above).
TEST(IntegrationMotionResiduals, VanishAtTheTruthWithoutNoise) {
  const IntegrationData data = Data({.poses = 12});
  const std::vector<MotionResidual> m =
      IntegrationMotionResiduals(data, AccelTruth(), kGravity, GyroTruth());
  ASSERT_EQ(m.size(), data.motions.size());
  for (const MotionResidual& r : m) {
    EXPECT_FALSE(r.left_out);
    EXPECT_LT(r.r.norm(), 1e-6);
    EXPECT_GT(r.covariance.determinant(), 0.0);
  }
}

// With white noise, at the truth and with the accelerometer known exactly, each
// motion's chi2 is chi-square with 2 degrees of freedom to first order: mean 2, sd 2.
// 20 seeds x 15 motions = 300 values, so the mean's sd is 2 / sqrt(300) = 0.115 for
// independent motions (neighbours share a pose's direction, which widens it a
// little); the tolerance 0.6 is 5 sd. A weight that left out the gyroscope's or the
// poses' noise would put the mean well above 3; one that doubled it, near 1.
TEST(IntegrationMotionResiduals, ChiSquareWithTwoDegreesOfFreedomUnderNoise) {
  sim::LogOptions o = ImuLog({});
  o.accelerometer.noise.white_sigma = 4.7e-3 * kGravity;
  o.gyroscope.noise.white_sigma = DegToRad(0.6);
  const IntegrationOptions options{
      .bias = GyroBiasSource::kAllRests, .accelerometer_from_poses = false, .solver = {}};
  double sum = 0.0;
  int count = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const sim::SyntheticLog log = sim::GenerateLog(o, seed);
    const IntegrationData data = IntegrationDataFromIntervals(
        log.t, log.accelerometer, log.gyroscope, sim::RestRanges(log),
        o.accelerometer.noise.white_sigma, o.gyroscope.noise.white_sigma);
    for (const MotionResidual& r :
         IntegrationMotionResiduals(data, AccelTruth(), kGravity, GyroTruth(), options)) {
      sum += r.chi2;
      ++count;
    }
  }
  EXPECT_EQ(count, 300);
  EXPECT_NEAR(sum / count, 2.0, 0.6);
}

// The Monte Carlo against the bound (IntegrationInformation) is
// tests/experiments/engine/integration_trial_test.cc: the trial as the engine runs
// it, 400 trials (a statistical test, not run under the sanitizers).

TEST(ValidateIntegrationData, NamesTheBadField) {
  IntegrationData data = Data({.poses = 8});
  data.motions.pop_back();
  try {
    ValidateIntegrationData(data, AccelTruth(), kGravity, {});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("IntegrationData.motions"), std::string::npos)
        << e.what();
  }
  data = Data({.poses = 8});
  data.gyroscope_sigma = 0.0;
  EXPECT_THROW(ValidateIntegrationData(data, AccelTruth(), kGravity, {}),
               std::invalid_argument);
  data = Data({.poses = 4});  // 6 + 3 residuals < 12 with the initial rest's bias
  EXPECT_THROW(
      ValidateIntegrationData(data, AccelTruth(), kGravity,
                              {.bias = GyroBiasSource::kInitialRest, .solver = {}}),
      std::invalid_argument);
  EXPECT_NO_THROW(ValidateIntegrationData(
      data, AccelTruth(), kGravity,
      {.bias = GyroBiasSource::kAllRests, .solver = {}}));  // 6 + 12
  data = Data({.poses = 2});  // 2 + 6 residuals < 12 with every rest's
  EXPECT_THROW(ValidateIntegrationData(data, AccelTruth(), kGravity,
                                       {.bias = GyroBiasSource::kAllRests, .solver = {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::estimators
