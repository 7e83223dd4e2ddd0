// MPM / MMPM: the Gauss-Helmert norm solver [Paper, Eqs. (7)-(10)].
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "estimators/crlb.h"
#include "estimators/method.h"
#include "sim/generator.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTurntableRadps = 30.0 * kDeg;

CalibrationModel Table1Gyroscope() {
  return CalibrationModel::FromParts(Eigen::Vector3d::Constant(3e-4),
                                     Eigen::Vector3d::Constant(0.05 * kDeg),
                                     Eigen::Vector3d::Constant(0.02 * kDeg));
}

std::vector<Eigen::Vector3d> WithoutFaces() {  // edges + corners: the T = I start
  const auto all = Cube26Directions();
  return {all.begin() + 6, all.end()};
}

// Exact data: the solution is the truth up to rounding of readings ~K, amplified
// by the scaled condition of the normal matrix (~1e2): 1e-12 relative to the
// parameter's scale (1 for SF and th, K for b) is a wide bound.
void ExpectRecovers(const CalibrationModel& truth,
                    const std::vector<Eigen::Vector3d>& dirs, double K) {
  const auto obs = NoiseFreeObservations(truth, dirs, K);
  const Estimate e = SolveGaussHelmertNorm(obs, K);
  ASSERT_TRUE(e.ok()) << e.message;
  // Not vacuous: th != 0, so neither start (SPM with th = 0, or T = I) is the truth,
  // and the solver had to iterate.
  ASSERT_GT(truth.theta_rad().cwiseAbs().minCoeff(), 1e-5);
  EXPECT_GE(e.iterations, 2);
  for (int j = 0; j < kNumParams; ++j) {
    const double scale = (j >= kBiasX && j <= kBiasZ) ? K : 1.0;
    EXPECT_NEAR(e.xi[j], truth.xi()[j], 1e-12 * scale) << ParamName(j);
  }
}

TEST(GaussHelmertNorm, RecoversAccelerometerExactly) {
  ExpectRecovers(Table1Accelerometer(), Cube26Directions(), kGravity);
  ExpectRecovers(LargeErrorAccelerometer(), Cube26Directions(), kGravity);
}

TEST(GaussHelmertNorm, RecoversTurntableGyroscopeExactly) {
  ExpectRecovers(Table1Gyroscope(), Cube26Directions(), kTurntableRadps);
}

TEST(GaussHelmertNorm, RecoversWithoutTheSixFaces) {
  ExpectRecovers(LargeErrorAccelerometer(), WithoutFaces(), kGravity);
}

// At the truth the returned covariance is the inverse GH normal matrix, which the
// CRLB module computes independently; they agree to rounding of a 9 x 9 inverse.
TEST(GaussHelmertNorm, CovarianceIsTheBoundAtTheTruth) {
  const CalibrationModel truth = Table1Accelerometer();
  const auto obs =
      NoiseFreeObservations(truth, Cube26Directions(), kGravity, 0.046, 4100);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  ASSERT_TRUE(e.ok());
  const Design design{Cube26Directions(), kGravity, 0.046, 4100};
  const Crlb bound = ComputeCrlb(Method::kNorm, truth, design);
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(std::sqrt(e.covariance(j, j)), bound.std[j], 1e-8 * bound.std[j]);
  }
}

// A one-sided set (a 60 deg cap about +z): the mean reading is ~0.75 K off the
// bias, a start the iteration diverged from; the sphere-fit start recovers it.
TEST(GaussHelmertNorm, RecoversFromAOneSidedSet) {
  ExpectRecovers(LargeErrorAccelerometer(), sim::MakePositionSet("cap:20:60").directions,
                 kGravity);
}

TEST(GaussHelmertNorm, TooFewPositionsIsInvalid) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), FaceDirections(), kGravity);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("at least 10"), std::string::npos) << e.message;
}

TEST(GaussHelmertNorm, NonFiniteReadingIsInvalid) {
  auto obs = NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  obs[7].mean.z() = std::numeric_limits<double>::infinity();
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("position 7"), std::string::npos) << e.message;
}

TEST(GaussHelmertNorm, NonPositiveReferenceIsInvalid) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  for (double K : {0.0, -kGravity, std::numeric_limits<double>::quiet_NaN()}) {
    const Estimate e = SolveGaussHelmertNorm(obs, K);
    EXPECT_EQ(e.status, Status::kInvalidInput);
    EXPECT_NE(e.message.find("reference magnitude"), std::string::npos) << e.message;
  }
}

TEST(GaussHelmertNorm, CoplanarDirectionsAreSingular) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), EquatorDirections(16), kGravity);
  const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign) << e.message;
  EXPECT_TRUE(e.xi.allFinite());
  EXPECT_TRUE(e.covariance.allFinite());
}

// Monte Carlo: M trials of the Table 1 accelerometer design (sigma 4.7 mg, 4100
// samples, aggregate noise). For each parameter, with s the CRLB std:
//  - mean error within k s / sqrt(M);
//  - RMS within k s / sqrt(2M) of s (the RMS of M normal errors has relative sd
//    1/sqrt(2M)); the estimator's bias and excess variance are O(sigma^2/K^2) ~ 1e-7.
// k = 4.5: two-sided p ~ 7e-6 per check, 18 checks. Seed fixed, not tuned.
TEST(GaussHelmertNorm, MonteCarloSpreadMatchesTheCramerRaoBound) {
  constexpr int kTrials = 400;
  constexpr double kK = 4.5;
  const CalibrationModel truth = Table1Accelerometer();
  const double sigma = 4.7e-3 * kGravity;
  sim::GeneratorOptions options;
  options.truth = {truth, {.white_sigma = sigma}};
  options.positions = sim::MakePositionSet("cube26");
  options.reference = kGravity;
  options.samples_per_position = 4100;
  const sim::Generator generator(options);
  const Crlb bound = ComputeCrlb(Method::kNorm, truth,
                                 {options.positions.directions, kGravity, sigma, 4100});
  std::vector<StaticObservation> obs(26);
  sim::GeneratorWorkspace workspace;
  ParamVector sum = ParamVector::Zero(), sum_sq = ParamVector::Zero();
  for (int t = 0; t < kTrials; ++t) {
    generator.Generate(/*seed=*/1, t, obs, workspace);
    const Estimate e = SolveGaussHelmertNorm(obs, kGravity);
    ASSERT_TRUE(e.ok()) << e.message;
    const ParamVector error = e.xi - truth.xi();
    sum += error;
    sum_sq += error.cwiseAbs2();
  }
  for (int j = 0; j < kNumParams; ++j) {
    const double s = bound.std[j];
    const double mean = sum[j] / kTrials, rms = std::sqrt(sum_sq[j] / kTrials);
    EXPECT_LE(std::abs(mean), kK * s / std::sqrt(kTrials)) << ParamName(j);
    EXPECT_NEAR(rms, s, kK * s / std::sqrt(2.0 * kTrials)) << ParamName(j);
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
