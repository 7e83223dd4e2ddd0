// SPDX-License-Identifier: BSD-3-Clause
// The full-weight Gauss-Helmert fit and the bound under correlated noise
// (correlated_norm_positions.h, crlb.h): exact recovery, the diagonal special case,
// the two routes to the information, and Monte Carlo under drift on the bound.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "estimators/base/number_text.h"
#include "estimators/bound/crlb.h"
#include "estimators/solvers/gauss_helmert.h"
#include "sim/generator.h"
#include "sim/mean_covariance.h"
#include "sim/rig.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMg = 1e-3 * kGravity;

PositionCovariance WhiteCovariance(int n, double variance) {
  return PositionCovariance(Eigen::MatrixXd::Identity(n, n) * variance);
}

double Scale(int j, double K) { return (j >= kBiasX && j <= kBiasZ) ? K : 1.0; }

// Exact data, correlated weight: the truth to rounding (the 1e-12 of
// gauss_helmert_test's exact recovery; the weight changes the conditioning by the
// spread of C's eigenvalues, < 1e2 here).
TEST(FullWeightTest, ExactDataGiveTheTruth) {
  const CalibrationModel truth = LargeErrorAccelerometer();
  for (const auto& dirs : {Cube26Directions(), RandomDirections(40, 7)}) {
    const auto obs = NoiseFreeObservations(truth, dirs, kGravity);
    const PositionCovariance C = DriftLikeCovariance(static_cast<int>(dirs.size()));
    const Estimate e = SolveGaussHelmertNorm(obs, kGravity, C);
    ASSERT_TRUE(e.ok()) << e.message;
    for (int j = 0; j < kNumParams; ++j) {
      EXPECT_NEAR(e.xi[j], truth.xi()[j], 1e-12 * Scale(j, kGravity)) << ParamName(j);
    }
  }
}

// C = v I is the paper's G: the same iterates up to rounding (the two solve the
// same normal equations in different orders; 1e-12 of the scale covers a few
// hundred roundings amplified by the condition ~1e2), and the same covariance.
TEST(FullWeightTest, AWhiteCovarianceIsTheDiagonalFit) {
  const auto obs = Cube26WithOneEdgeOff(Table1Accelerometer(), kGravity);
  const Estimate diagonal = SolveGaussHelmertNorm(obs, kGravity);
  const Estimate full =
      SolveGaussHelmertNorm(obs, kGravity, WhiteCovariance(26, obs[0].MeanVariance()));
  ASSERT_TRUE(diagonal.ok() && full.ok());
  EXPECT_GE(diagonal.iterations, 2);  // the start was not the answer
  EXPECT_EQ(full.iterations, diagonal.iterations);
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(full.xi[j], diagonal.xi[j], 1e-12 * Scale(j, kGravity)) << ParamName(j);
    EXPECT_NEAR(full.covariance(j, j), diagonal.covariance(j, j),
                1e-9 * diagonal.covariance(j, j))
        << ParamName(j);
  }
}

// The information A^T M^-1 A equals the Schur complement of the nuisance directions
// in the explicit model (crlb.h), with a correlated C. The two share no code but
// ForwardJacobian; each is a few hundred roundings of a matrix with condition
// ~1e4 (the drift weight), so 1e-9 of the largest entry in scaled units is wide.
TEST(FullWeightTest, NormInformationIsTheExplicitModelsSchurComplement) {
  for (const auto& dirs : {Cube26Directions(), RandomDirections(15, 3)}) {
    Design design{dirs, kGravity, 0.0, 0};
    design.covariance = DriftLikeCovariance(static_cast<int>(dirs.size()));
    const ParamMatrix gh = FisherGaussHelmertNorm(Table1Accelerometer(), design);
    const ParamMatrix explicit_model = FisherExplicitNorm(Table1Accelerometer(), design);
    ParamVector s;
    for (int j = 0; j < kNumParams; ++j) s[j] = 1.0 / std::sqrt(gh(j, j));
    const ParamMatrix scaled = s.asDiagonal() * (gh - explicit_model) * s.asDiagonal();
    EXPECT_LE(scaled.cwiseAbs().maxCoeff(), 1e-9);
  }
}

// The known-orientation information against H^T W H of the stacked means with
// W = (I_3 (x) C)^-1, formed densely here.
TEST(FullWeightTest, KnownOrientationInformationIsTheStackedGeneralisedLeastSquares) {
  const auto dirs = Cube26Directions();
  const int n = 26;
  const PositionCovariance C = DriftLikeCovariance(n);
  Design design{dirs, kGravity, 0.0, 0};
  design.covariance = C;
  const CalibrationModel truth = Table1Accelerometer();
  Eigen::MatrixXd H(3 * n, kNumParams);
  for (int i = 0; i < n; ++i) {
    H.block<3, kNumParams>(3 * i, 0) =
        truth.ForwardJacobian(kGravity * dirs[static_cast<std::size_t>(i)]);
  }
  const Eigen::MatrixXd C_inverse = C.matrix().inverse();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      W.block<3, 3>(3 * i, 3 * j) = C_inverse(i, j) * Eigen::Matrix3d::Identity();
    }
  }
  const ParamMatrix expected = H.transpose() * W * H;
  const ParamMatrix J = FisherKnownOrientation(truth, design);
  ParamVector s;
  for (int j = 0; j < kNumParams; ++j) s[j] = 1.0 / std::sqrt(expected(j, j));
  EXPECT_LE((s.asDiagonal() * (J - expected) * s.asDiagonal()).cwiseAbs().maxCoeff(),
            1e-9);
}

// A diagonal covariance of sigma^2 / N_i is the white design: the same bound for
// every method, to rounding (1e-12 relative: both are a few dozen roundings of
// the same sums).
TEST(FullWeightTest, ADiagonalCovarianceGivesTheWhiteBound) {
  const auto dirs = Cube26Directions();
  const double sigma = 4.7 * kMg;
  const Design white{dirs, kGravity, sigma, 4100};
  Design full = white;
  full.covariance = WhiteCovariance(26, sigma * sigma / 4100);
  for (const Method m :
       {Method::kSixPosition, Method::kKnownOrientationLsq, Method::kNorm}) {
    const Crlb a = ComputeCrlb(m, Table1Accelerometer(), white);
    const Crlb b = ComputeCrlb(m, Table1Accelerometer(), full);
    EXPECT_EQ(a.observable, b.observable);
    for (int j = 0; j < kNumParams; ++j) {
      EXPECT_NEAR(b.std[j], a.std[j], 1e-12 * a.std[j]) << ParamName(j);
    }
  }
}

TEST(FullWeightTest, ACovarianceOfTheWrongSizeIsRefused) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
  ExpectInvalidArgument(
      [&] { SolveGaussHelmertNorm(obs, kGravity, WhiteCovariance(25, 1e-8)); },
      "covariance");
  Design design{Cube26Directions(), kGravity, 0.0, 0};
  design.covariance = WhiteCovariance(6, 1e-8);
  ExpectInvalidArgument(
      [&] { ComputeCrlb(Method::kNorm, Table1Accelerometer(), design); },
      "Design.covariance");
  Eigen::MatrixXd asymmetric = Eigen::MatrixXd::Identity(2, 2);
  asymmetric(0, 1) = 0.5;
  ExpectInvalidArgument([&] { PositionCovariance c(asymmetric); }, "symmetric");
  ExpectInvalidArgument([&] { PositionCovariance c(-Eigen::MatrixXd::Identity(2, 2)); },
                        "positive definite");
}

// ---- Monte Carlo under drift ------------------------------------------------------

struct DriftCase {
  sim::SensorKind sensor;
  CalibrationModel truth;
  double reference;  // K with sign [m/s^2 | rad/s]
  sim::NoiseModel noise;
};

// results/convergence_drift's noise (experiments/configs/convergence_drift.yaml;
// the gyroscope with a turn-on bias besides):
// 819.2 Hz, 10 s between positions, cube26 at 4100 samples a position.
DriftCase AccelerometerDrift() {
  sim::NoiseModel n;
  n.white_sigma = 4.7 * kMg;
  n.bias_instability_sigma = 0.2 * kMg;
  n.bias_instability_tau_s = 100.0;
  n.random_walk_per_sqrt_s = 0.02 * kMg;
  return {sim::SensorKind::kAccelerometer, Table1Accelerometer(), kGravity, n};
}
DriftCase GyroscopeDrift() {
  sim::NoiseModel n;
  n.white_sigma = 0.6 * kDeg;
  n.bias_instability_sigma = 0.015 * kDeg;
  n.bias_instability_tau_s = 100.0;
  n.random_walk_per_sqrt_s = 0.002 * kDeg;
  n.turn_on_sigma = 0.01 * kDeg;
  const CalibrationModel truth = CalibrationModel::FromParts(
      Eigen::Vector3d::Constant(3e-4), Eigen::Vector3d::Constant(0.05 * kDeg),
      Eigen::Vector3d::Constant(0.02 * kDeg));
  return {sim::SensorKind::kGyroscope, truth, 30.0 * kDeg, n};
}

// M = 2000 trials of the full-weight fit from sim's generator: each parameter's
// RMS error against the bound under the same covariance. An efficient estimator
// has e ~ N(0, crlb^2), so RMS / crlb has a relative standard error of
// 1 / sqrt(2M) = 1.6 %; tolerance k = 5 of it (8 %), over 9 parameters.
void ExpectFullWeightOnTheBound(const DriftCase& c) {
  constexpr int kTrials = 2000, kSamples = 4100;
  sim::GeneratorOptions g;
  g.sensor = c.sensor;
  g.truth = {c.truth, c.noise};
  g.positions = sim::MakePositionSet("cube26");
  g.reference = c.reference;
  g.samples_per_position = kSamples;
  g.sample_rate_hz = 819.2;
  g.transition_s = 10.0;
  const sim::Generator generator(g);
  const std::vector<int> samples(26, kSamples);
  const PositionCovariance C(
      sim::PositionMeanCovariance({c.noise, g.sample_rate_hz, g.transition_s}, samples));
  // The directions in the order the generator visits them: C pairs with that order.
  Design design{sim::NominalDirections(g.positions, c.reference, false),
                std::abs(c.reference), 0.0, 0};
  design.covariance = C;
  const Crlb bound = ComputeCrlb(Method::kNorm, c.truth, design);
  ASSERT_EQ(bound.rank, kNumParams);
  std::vector<StaticObservation> obs(26);
  sim::GeneratorWorkspace ws;
  ParamVector squared = ParamVector::Zero();
  for (int t = 0; t < kTrials; ++t) {
    generator.Generate(5, static_cast<std::uint64_t>(t), obs, ws);
    const Estimate e = SolveGaussHelmertNorm(obs, std::abs(c.reference), C);
    ASSERT_TRUE(e.ok()) << e.message;
    squared += (e.xi - c.truth.xi()).cwiseAbs2();
  }
  const double tolerance = 5.0 / std::sqrt(2.0 * kTrials);
  for (int j = 0; j < kNumParams; ++j) {
    const double rms = std::sqrt(squared[j] / kTrials);
    EXPECT_NEAR(rms / bound.std[j], 1.0, tolerance)
        << ParamName(j) << ": rms " << NumberText(rms) << ", bound "
        << NumberText(bound.std[j]);
  }
}

TEST(FullWeightTest, MonteCarloSitsOnTheDriftBoundAccelerometer) {
  ExpectFullWeightOnTheBound(AccelerometerDrift());
}

TEST(FullWeightTest, MonteCarloSitsOnTheDriftBoundGyroscope) {
  ExpectFullWeightOnTheBound(GyroscopeDrift());
}

}  // namespace
}  // namespace mpcal::estimators::testing
