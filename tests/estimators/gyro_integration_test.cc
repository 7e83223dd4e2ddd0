#include "estimators/gyro_integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "estimators/integration_data.h"
#include "estimators/method.h"
#include "estimators/nonlinear_least_squares.h"
#include "sim/log_generator.h"

namespace mpcal::estimators {
namespace {

constexpr double kGravity = 9.80665;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

struct ImuSetup {
  double fs = 100.0;
  int poses = 16;
  double dwell_s = 2.0;
  double accel_sigma = 0.0;  // [m/s^2]
  double gyro_sigma = 0.0;   // [rad/s]
};

CalibrationModel AccelTruth() {
  return CalibrationModel::FromParts({0.004, -0.003, 0.006}, {0.12, -0.08, 0.2},
                                     {0.0014, -0.0009, 0.0021});
}

GyroFrameModel GyroTruth() {
  return GyroFrameModel(
      CalibrationModel::FromParts({0.002, 0.003, -0.002}, {0.005, -0.0035, 0.0017},
                                  {0.0005, 0.0009, -0.0007}),
      Eigen::Vector3d(0.01, -0.02, 0.015));
}

// A handheld IMU calibration as a user records it: 30 s static, then the poses,
// 2 s moves with wobble and a random twist, +-10 % timestamp jitter.
sim::LogOptions ImuLog(const ImuSetup& setup) {
  sim::LogOptions o;
  o.accelerometer.model = AccelTruth();
  o.accelerometer.noise.white_sigma = setup.accel_sigma;
  o.gyroscope.model = GyroTruth().paper();
  o.gyroscope.noise.white_sigma = setup.gyro_sigma;
  o.gyroscope_rotation_rad = GyroTruth().rho_rad();
  o.positions = sim::MakePositionSet("fibonacci:" + std::to_string(setup.poses));
  o.samples_per_position = static_cast<int>(std::lround(setup.dwell_s * setup.fs));
  o.sample_rate_hz = setup.fs;
  o.motion = {.initial_static_s = 30.0,
              .motion_s = 2.0,
              .handheld_deg = 5.0,
              .twist_deg = 45.0,
              .timestamp_jitter = 0.1};
  return o;
}

IntegrationData Data(const ImuSetup& setup, std::uint64_t trial) {
  const sim::SyntheticLog log = sim::GenerateLog(ImuLog(setup), 21, trial);
  const std::vector<SampleRange> rests = sim::RestRanges(log);
  // Noise-free data still need a positive weight: any sigma gives the same fit.
  const double sa = setup.accel_sigma > 0 ? setup.accel_sigma : 0.01;
  const double sg = setup.gyro_sigma > 0 ? setup.gyro_sigma : 0.01;
  return IntegrationDataFromIntervals(log.t, log.accelerometer, log.gyroscope, rests, sa,
                                      sg);
}

// The accelerometer by MPM on the same poses, as the log pipeline does.
CalibrationModel FitAccelerometer(const IntegrationData& data) {
  std::vector<StaticObservation> observations;
  for (const StaticPose& pose : data.poses) {
    observations.push_back({.mean = pose.accelerometer_mean,
                            .sample_count = pose.samples,
                            .sigma = data.accelerometer_sigma,
                            .direction = std::nullopt});
  }
  const Estimate e = Calibrate(Method::kNorm, observations, kGravity);
  EXPECT_TRUE(e.ok()) << e.message;
  return CalibrationModel(e.xi);
}

double MaxError(const GyroParamVector& a, const GyroParamVector& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Noise-free: the truth to the integration error, which is fourth order in the
// sample period (rotation_integration_test: 2.4e-6 rad on the worst of such moves
// at 100 Hz, 16 times less per doubling). Measured here: 9e-8 at 100 Hz, 6.5e-9 at
// 200 Hz, and at the ADIS16354's own 819.2 Hz (6.5e-9 / (4.1)^4 = 2e-11) below
// the 1e-9 the log path is held to. Tolerances: 10x the measured, then 1e-9.
TEST(CalibrateGyroByIntegration, RecoversTheTruthWithoutNoise) {
  for (const double fs : {100.0, 200.0, 819.2}) {
    const ImuSetup setup{.fs = fs};
    const IntegrationData data = Data(setup, 0);
    for (const GyroBiasPoses bias : {GyroBiasPoses::kFirst, GyroBiasPoses::kAll}) {
      const GyroEstimate e = CalibrateGyroByIntegration(
          data, AccelTruth(), kGravity,
          IntegrationOptions{.bias_poses = bias, .solver = {}});
      ASSERT_TRUE(e.ok()) << e.message;
      const double error = MaxError(e.xi, GyroTruth().xi());
      std::printf("fs %.0f Hz, bias %d: max |xi - truth| = %.3g\n", fs,
                  static_cast<int>(bias), error);
      EXPECT_LT(error, fs == 100.0 ? 1e-6 : fs == 200.0 ? 1e-7 : 1e-9);
      EXPECT_GT(MaxError(GyroParamVector::Zero(), GyroTruth().xi()),
                1e-3);  // not the start
    }
  }
}

TEST(EvaluateIntegrationResiduals, JacobianMatchesCentralDifferences) {
  const IntegrationData data = Data({.poses = 12}, 0);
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

// Monte Carlo against the bound: the same motion (one design), the noise of each
// trial; the accelerometer calibrated by MPM on each trial's poses, so its error is
// in both. RMS of every parameter within 5 RMS / sqrt(2 M) of the bound's sigma,
// mean within 5 sigma / sqrt(M). ADIS16354-like noise per sample at 100 Hz.
TEST(CalibrateGyroByIntegration, MonteCarloSpreadIsTheBound) {
  const ImuSetup noisy{
      .poses = 12, .dwell_s = 1.0, .accel_sigma = 0.046, .gyro_sigma = 0.6 * kDegree};
  const ImuSetup clean{.poses = 12, .dwell_s = 1.0};
  IntegrationData truth_data = Data(clean, 0);
  truth_data.accelerometer_sigma = noisy.accel_sigma;
  truth_data.gyroscope_sigma = noisy.gyro_sigma;
  const GyroParamMatrix information =
      IntegrationInformation(truth_data, AccelTruth(), GyroTruth(), kGravity);
  const GyroParamMatrix bound = information.inverse();
  constexpr int kTrials = 400;
  GyroParamVector sum = GyroParamVector::Zero(), sum_squares = GyroParamVector::Zero();
  for (int trial = 1; trial <= kTrials; ++trial) {
    const IntegrationData data = Data(noisy, trial);
    const GyroEstimate e =
        CalibrateGyroByIntegration(data, FitAccelerometer(data), kGravity);
    ASSERT_TRUE(e.ok()) << "trial " << trial << ": " << e.message;
    const GyroParamVector error = e.xi - GyroTruth().xi();
    sum += error;
    sum_squares += error.cwiseProduct(error);
  }
  for (int j = 0; j < kNumGyroParams; ++j) {
    const double sigma = std::sqrt(bound(j, j));
    const double rms = std::sqrt(sum_squares[j] / kTrials);
    std::printf("%-8s bound %.3g  rms %.3g  ratio %.3f\n",
                std::string(GyroParamName(j)).c_str(), sigma, rms, rms / sigma);
    EXPECT_NEAR(rms / sigma, 1.0, 5.0 / std::sqrt(2.0 * kTrials)) << GyroParamName(j);
    EXPECT_LT(std::abs(sum[j] / kTrials), 5.0 * sigma / std::sqrt(kTrials))
        << GyroParamName(j);
  }
}

TEST(ValidateIntegrationData, NamesTheBadField) {
  IntegrationData data = Data({.poses = 8}, 0);
  data.motions.pop_back();
  try {
    ValidateIntegrationData(data, AccelTruth(), kGravity, {});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("IntegrationData.motions"), std::string::npos)
        << e.what();
  }
  data = Data({.poses = 8}, 0);
  data.gyroscope_sigma = 0.0;
  EXPECT_THROW(ValidateIntegrationData(data, AccelTruth(), kGravity, {}),
               std::invalid_argument);
  data = Data({.poses = 4}, 0);  // 6 + 3 residuals < 12
  EXPECT_THROW(ValidateIntegrationData(data, AccelTruth(), kGravity, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::estimators
