// SPDX-License-Identifier: BSD-3-Clause
// MSPM with the mounting rotation (known_orientation_lsq.h, mounting_rotation.h):
// exact recovery, the methods that refuse it, and its Monte Carlo spread against the
// bound (mounted_crlb.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "estimators/bound/mounted_crlb.h"
#include "estimators/solvers/fit_diagnostics.h"
#include "estimators/solvers/method.h"
#include "sim/normal.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kSigma = 4.7e-3 * kGravity;  // per sample [m/s^2], Table 1's
constexpr int kSamples = 100;                 // per position

// A rotation of `degrees` about a fixed axis with every component non-zero.
Eigen::Vector3d Rotation(double degrees) {
  return degrees * kDegree * Eigen::Vector3d(0.6, -0.48, 0.64);
}

// Readings of (M1) at the directions (fixture frame), plus sigma times the normals
// of (seed, trial) when noisy.
std::vector<StaticObservation> MountedObservations(
    const CalibrationModel& truth, const Eigen::Vector3d& phi,
    const std::vector<Eigen::Vector3d>& directions, bool noisy = false,
    std::uint64_t seed = 0, std::uint64_t trial = 0) {
  std::vector<double> z(3 * directions.size(), 0.0);
  if (noisy) sim::PreciseNormals(sim::MakeRandomKey(seed, trial), {}, 0, z);
  const double s = kSigma / std::sqrt(static_cast<double>(kSamples));
  std::vector<StaticObservation> obs;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const Eigen::Vector3d e(z[3 * i], z[3 * i + 1], z[3 * i + 2]);
    obs.push_back({.mean = MountedForward(truth, phi, kGravity * directions[i]) + s * e,
                   .sample_count = kSamples,
                   .sigma = kSigma,
                   .direction = directions[i]});
  }
  return obs;
}

// Exact data: the residual is rounding of readings ~10 (~2e-15) through the 4 x 4
// normal equations and the split (condition ~10): 1e-12 is a wide bound.
void ExpectRecovers(const CalibrationModel& truth, double degrees,
                    const std::vector<Eigen::Vector3d>& directions) {
  const Eigen::Vector3d phi = Rotation(degrees);
  const auto obs = MountedObservations(truth, phi, directions);
  const Estimate e = Calibrate(Method::kKnownOrientationLsq, obs, kGravity, {},
                               MountingRotation::kEstimate);
  ASSERT_TRUE(e.ok()) << e.message;
  ASSERT_TRUE(e.mounting.has_value());
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(e.xi[j], truth.xi()[j], 1e-12) << ParamName(j) << " at " << degrees;
  }
  EXPECT_LE((e.mounting->phi_rad - phi).cwiseAbs().maxCoeff(), 1e-12) << degrees;
  EXPECT_TRUE((e.mounting->covariance.diagonal().array() > 0.0).all());
  // Not vacuous: without the rotation, MSPM puts it into th.
  const Estimate plain = SolveKnownOrientationLsq(obs, kGravity);
  ASSERT_TRUE(plain.ok());
  EXPECT_GT((plain.xi - truth.xi()).segment<3>(kThetaYz).cwiseAbs().maxCoeff(),
            0.3 * degrees * kDegree);
}

TEST(MountedKnownOrientation, RecoversTheRotationExactly) {
  for (const double degrees : {0.5, 2.0}) {
    ExpectRecovers(Table1Accelerometer(), degrees, Cube26Directions());
    ExpectRecovers(LargeErrorAccelerometer(), degrees, Cube26Directions());
    ExpectRecovers(LargeErrorAccelerometer(), degrees, FaceDirections());
    ExpectRecovers(Table1Accelerometer(), degrees, RandomDirections(12, 5));
  }
}

// The directions must span the affine hull: twelve on the equator leave the matrix's
// z column and the bias apart undetermined.
TEST(MountedKnownOrientation, CoplanarDirectionsAreSingular) {
  const auto obs =
      MountedObservations(Table1Accelerometer(), Rotation(1.0), EquatorDirections(12));
  const Estimate e = SolveMountedKnownOrientationLsq(obs, kGravity);
  EXPECT_EQ(e.status, Status::kSingularDesign) << e.message;
  EXPECT_FALSE(e.mounting.has_value());
}

TEST(MountedKnownOrientation, FlippedAxisIsInvalidInput) {
  auto obs = MountedObservations(Table1Accelerometer(), Rotation(1.0), FaceDirections());
  for (StaticObservation& o : obs) o.mean.z() = -o.mean.z();
  const Estimate e = SolveMountedKnownOrientationLsq(obs, kGravity);
  EXPECT_EQ(e.status, Status::kInvalidInput);
  EXPECT_NE(e.message.find("det <= 0"), std::string::npos) << e.message;
}

// SPM and the norm methods do not estimate it (mounting_rotation.h, Observability).
TEST(MountedKnownOrientation, OtherMethodsRefuseIt) {
  const auto obs =
      MountedObservations(Table1Accelerometer(), Rotation(1.0), Cube26Directions());
  const Estimate norm =
      Calibrate(Method::kNorm, obs, kGravity, {}, MountingRotation::kEstimate);
  EXPECT_EQ(norm.status, Status::kInvalidInput);
  EXPECT_NE(norm.message.find("not observable"), std::string::npos) << norm.message;
  const Estimate spm =
      Calibrate(Method::kSixPosition, obs, kGravity, {}, MountingRotation::kEstimate);
  EXPECT_EQ(spm.status, Status::kInvalidInput);
  EXPECT_NE(spm.message.find("second order"), std::string::npos) << spm.message;
  EXPECT_TRUE(MountingRotationRefusal(Method::kKnownOrientationLsq) == std::nullopt);
}

// The norm condition cannot see it: a rotated sensor's readings give the norm
// method's fit of the unrotated one, to rounding (the same readings' norms).
TEST(MountedKnownOrientation, NormMethodIsBlindToTheRotation) {
  const CalibrationModel truth = Table1Accelerometer();
  const auto rotated = MountedObservations(truth, Rotation(2.0), Cube26Directions());
  const Estimate e = Calibrate(Method::kNorm, rotated, kGravity);
  ASSERT_TRUE(e.ok()) << e.message;
  // Gauss-Helmert iterations to its 1e-10 step tolerance on exact data.
  EXPECT_LE((e.xi - truth.xi()).cwiseAbs().maxCoeff(), 1e-9);
}

// With the rotation the fit has 12 parameters: redundancy 3n - 12, and exact data
// leave Omega at rounding.
TEST(MountedKnownOrientation, DiagnosticsCountTheRotation) {
  const auto obs =
      MountedObservations(LargeErrorAccelerometer(), Rotation(2.0), FaceDirections());
  const Estimate e = SolveMountedKnownOrientationLsq(obs, kGravity);
  ASSERT_TRUE(e.ok()) << e.message;
  const FitDiagnostics d = DiagnoseFit(Method::kKnownOrientationLsq, obs, kGravity, e);
  EXPECT_EQ(d.redundancy, 3 * 6 - 12);
  EXPECT_LT(d.weighted_sum_of_squares, 1e-12);
  Estimate plain = e;
  plain.mounting.reset();
  EXPECT_GT(DiagnoseFit(Method::kKnownOrientationLsq, obs, kGravity, plain)
                .weighted_sum_of_squares,
            1e3);  // the same xi without the rotation misfits
}

// Monte Carlo on the six faces with a 2-degree rotation, M trials of white noise:
// every one of the twelve has its mean error within k sd / sqrt(M) of 0 and its RMS
// error within k RMS / sqrt(2M) of the bound (the sd of a sample RMS of M normals),
// k = 4.5 (a 7e-6 two-sided chance each); sigma0^2 averages 1 within
// k sqrt(2 / (r M)) (chi^2_r / r has variance 2 / r).
TEST(MountedKnownOrientation, MonteCarloSpreadMeetsTheBound) {
  constexpr int kTrials = 2000;
  constexpr double k = 4.5;
  const CalibrationModel truth = LargeErrorAccelerometer();
  const Eigen::Vector3d phi = Rotation(2.0);
  const std::vector<Eigen::Vector3d> faces = FaceDirections();
  const MountedCrlb bound = ComputeMountedCrlb(truth, phi,
                                               {.directions = faces,
                                                .K = kGravity,
                                                .sigma = kSigma,
                                                .samples_per_position = kSamples});
  ASSERT_TRUE(bound.regular);
  MountedVector sum = MountedVector::Zero(), sum_squares = MountedVector::Zero();
  double sum_variance_factor = 0.0;
  for (int t = 0; t < kTrials; ++t) {
    const auto obs =
        MountedObservations(truth, phi, faces, true, 2027, static_cast<std::uint64_t>(t));
    const Estimate e = SolveMountedKnownOrientationLsq(obs, kGravity);
    ASSERT_TRUE(e.ok()) << e.message;
    MountedVector error;
    error << e.xi - truth.xi(), e.mounting->phi_rad - phi;
    sum += error;
    sum_squares += error.cwiseAbs2();
    sum_variance_factor +=
        *DiagnoseFit(Method::kKnownOrientationLsq, obs, kGravity, e).variance_factor;
  }
  const double m = kTrials;
  for (int j = 0; j < kNumMountedParams; ++j) {
    const double sd = bound.std[j];
    EXPECT_NEAR(sum[j] / m, 0.0, k * sd / std::sqrt(m)) << j;
    EXPECT_NEAR(std::sqrt(sum_squares[j] / m), sd, k * sd / std::sqrt(2.0 * m)) << j;
  }
  EXPECT_NEAR(sum_variance_factor / m, 1.0, k * std::sqrt(2.0 / (6.0 * m)));
}

// The bound: its xi block at phi = 0 is FisherKnownOrientation's (the same rows),
// and the rotation costs th precision (they share A's off-diagonal entries) but no
// precision of SF or b on the faces (the faces' differences give A's diagonal and b
// alone).
TEST(MountedKnownOrientation, BoundGainsTheThreeAngles) {
  const Design design{.directions = FaceDirections(),
                      .K = kGravity,
                      .sigma = kSigma,
                      .samples_per_position = kSamples};
  const CalibrationModel truth = Table1Accelerometer();
  const MountedMatrix J =
      FisherMountedKnownOrientation(truth, Eigen::Vector3d::Zero(), design);
  const ParamMatrix plain = FisherKnownOrientation(truth, design);
  EXPECT_LE((J.topLeftCorner<kNumParams, kNumParams>() - plain).cwiseAbs().maxCoeff(),
            1e-9 * plain.cwiseAbs().maxCoeff());
  const MountedCrlb mounted = ComputeMountedCrlb(truth, Rotation(2.0), design);
  const Crlb unmounted = ComputeCrlb(Method::kKnownOrientationLsq, truth, design);
  ASSERT_TRUE(mounted.regular);
  for (int j = kThetaYz; j <= kThetaZx; ++j) {
    EXPECT_GT(mounted.std[j], 1.2 * unmounted.std[j]) << ParamName(j);
  }
  for (int j = kSfX; j <= kBiasZ; ++j) {
    EXPECT_NEAR(mounted.std[j], unmounted.std[j], 0.01 * unmounted.std[j])
        << ParamName(j);
  }
  EXPECT_THROW(ComputeMountedCrlb(truth, Rotation(2.0),
                                  {.directions = FaceDirections(),
                                   .K = kGravity,
                                   .covariance = DriftLikeCovariance(6)}),
               std::invalid_argument);
}

// Coverage of the 95 % intervals e +- 1.96 sd (the fit's own covariance, known
// sigma) over 400 seeds: each of the twelve covers k of M trials, k ~ Binomial(M,
// 0.95) to first order in the noise (the model is linear in (A, b)); |k - 0.95 M| <=
// 4 sqrt(M 0.95 0.05) (a 6e-5 two-sided chance each by the normal approximation).
TEST(MountedKnownOrientation, IntervalsCoverTheTruth) {
  constexpr int kSeeds = 400;
  const CalibrationModel truth = Table1Accelerometer();
  const Eigen::Vector3d phi = Rotation(2.0);
  std::array<int, kNumMountedParams> covered{};
  for (int s = 0; s < kSeeds; ++s) {
    const auto obs = MountedObservations(truth, phi, Cube26Directions(), true,
                                         static_cast<std::uint64_t>(5000 + s), 0);
    const Estimate e = SolveMountedKnownOrientationLsq(obs, kGravity);
    ASSERT_TRUE(e.ok()) << e.message;
    for (int j = 0; j < kNumMountedParams; ++j) {
      const bool angle = j >= kMountingX;
      const double error = angle
                               ? e.mounting->phi_rad[j - kMountingX] - phi[j - kMountingX]
                               : e.xi[j] - truth.xi()[j];
      const double variance = angle
                                  ? e.mounting->covariance(j - kMountingX, j - kMountingX)
                                  : e.covariance(j, j);
      covered[static_cast<std::size_t>(j)] +=
          std::abs(error) <= 1.96 * std::sqrt(variance);
    }
  }
  const double expected = 0.95 * kSeeds;
  const double tolerance = 4.0 * std::sqrt(kSeeds * 0.95 * 0.05);
  for (int j = 0; j < kNumMountedParams; ++j) {
    EXPECT_NEAR(covered[static_cast<std::size_t>(j)], expected, tolerance) << j;
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
