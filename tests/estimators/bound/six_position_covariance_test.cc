// SPDX-License-Identifier: BSD-3-Clause
// SPM's own covariance (bound/six_position_covariance.h) against three independent
// routes: the covariance SolveSixPosition reports from its observations (white
// noise), the estimator's own linear map carried through a correlated covariance,
// and a Monte Carlo of the estimator on sim's generator under drift.
#include "estimators/bound/six_position_covariance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "estimators/base/number_text.h"
#include "estimators/solvers/six_position.h"
#include "sim/generator.h"
#include "sim/mean_covariance.h"
#include "sim/rig.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kMg = 1e-3 * kGravity;
constexpr double kSigma = 4.7 * kMg;

// cube26 with the faces +x and -z visited again, and counts that differ by visit:
// SPM weighs a face's visits by N_i and ignores the edges and corners.
Design MixedDesign() {
  std::vector<Eigen::Vector3d> directions = Cube26Directions();
  directions.push_back(Eigen::Vector3d::UnitX());
  directions.push_back(-Eigen::Vector3d::UnitZ());
  std::vector<int> samples;
  for (std::size_t i = 0; i < directions.size(); ++i) {
    samples.push_back(1000 + 137 * static_cast<int>(i));
  }
  return {.directions = directions,
          .K = kGravity,
          .sigma = kSigma,
          .samples_per_position = 0,
          .samples = samples};
}

std::vector<StaticObservation> ExactObservations(const Design& design) {
  std::vector<StaticObservation> obs;
  for (std::size_t i = 0; i < design.directions.size(); ++i) {
    const Eigen::Vector3d& u = design.directions[i];
    obs.push_back({.mean = Table1Accelerometer().Forward(design.K * u),
                   .sample_count = design.samples[i],
                   .sigma = design.sigma,
                   .direction = u});
  }
  return obs;
}

// Both are sums of a few products of the same numbers, in another order: a few
// roundings of entries of their own size (1e-14 relative).
TEST(SixPositionCovariance, IsTheCovarianceTheSolverReportsUnderWhiteNoise) {
  const Design design = MixedDesign();
  const std::optional<ParamMatrix> covariance = SixPositionCovariance(design);
  ASSERT_TRUE(covariance.has_value());
  const Estimate e = SolveSixPosition(ExactObservations(design), design.K);
  ASSERT_TRUE(e.ok()) << e.message;
  for (int j = 0; j < kNumParams; ++j) {
    for (int k = 0; k < kNumParams; ++k) {
      const double scale = std::sqrt(e.covariance(j, j) * e.covariance(k, k));
      EXPECT_NEAR((*covariance)(j, k), e.covariance(j, k), 1e-14 * scale)
          << ParamName(j) << ", " << ParamName(k);
    }
  }
  EXPECT_TRUE(covariance->bottomRows<3>().isZero(0.0));  // th not estimated
}

// On the six faces the bias reads two of the six faces' readings the bound counts:
// its std is sqrt(3) times the bound's, its scale factor's the bound's (crlb_test).
TEST(SixPositionCovariance, IsSqrtThreeTimesTheBoundForTheBiasOnSixFaces) {
  const Design design{.directions = FaceDirections(),
                      .K = kGravity,
                      .sigma = kSigma,
                      .samples_per_position = 4100};
  const ParamVector spm = SixPositionCovariance(design)->diagonal().cwiseSqrt();
  const Crlb crlb = ComputeCrlb(Method::kSixPosition, Table1Accelerometer(), design);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(spm[kBiasX + a], std::sqrt(3.0) * crlb.std[kBiasX + a],
                1e-13 * spm[kBiasX + a]);
    EXPECT_NEAR(spm[kSfX + a], crlb.std[kSfX + a], 1e-13 * spm[kSfX + a]);
  }
}

// SPM is linear in the stacked means l (3n): xi = c + G l. G by unit steps of each
// mean (differences of estimates near 1: 1e-16 absolute on entries of at least
// 1/(2K) = 0.05, so 1e-14 relative, and 1e-13 in the products), then Var xi =
// G (I_3 (x) C) G^T, against the closed form under a covariance that correlates
// every visit.
TEST(SixPositionCovariance, CarriesACorrelatedCovarianceThroughTheEstimator) {
  Design design = MixedDesign();
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  design.covariance = DriftLikeCovariance(static_cast<int>(n));
  const std::vector<StaticObservation> exact = ExactObservations(design);
  const ParamVector at = SolveSixPosition(exact, design.K).xi;
  Eigen::MatrixXd G(kNumParams, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      std::vector<StaticObservation> stepped = exact;
      stepped[static_cast<std::size_t>(i)].mean[a] += 1.0;
      G.col(3 * i + a) = SolveSixPosition(stepped, design.K).xi - at;
    }
  }
  Eigen::MatrixXd stacked = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      stacked.block<3, 3>(3 * i, 3 * j)
          .diagonal()
          .setConstant(design.covariance->matrix()(i, j));
    }
  }
  const Eigen::MatrixXd expected = G * stacked * G.transpose();
  const ParamMatrix covariance = *SixPositionCovariance(design);
  for (int j = 0; j < kNumParams; ++j) {
    for (int k = 0; k < kNumParams; ++k) {
      const double scale = std::sqrt(expected(j, j) * expected(k, k));
      EXPECT_NEAR(covariance(j, k), expected(j, k), 1e-12 * scale)
          << ParamName(j) << ", " << ParamName(k);
    }
  }
}

// M = 20000 trials of SPM on `six` from sim's generator under bias instability and a
// random walk (aggregate mode: the exact law of the window means). SPM is unbiased,
// so each RMS error over its std has the relative standard error 1/sqrt(2M) = 0.5 %;
// k = 5 of it over six parameters.
TEST(SixPositionCovariance, MatchesAMonteCarloOfTheEstimatorUnderDrift) {
  constexpr int kTrials = 20000, kSamples = 4100;
  sim::NoiseModel noise;
  noise.white_sigma = kSigma;
  noise.bias_instability_sigma = 0.2 * kMg;
  noise.bias_instability_tau_s = 100.0;
  noise.random_walk_per_sqrt_s = 0.02 * kMg;
  sim::GeneratorOptions g;
  g.sensor = sim::SensorKind::kAccelerometer;
  g.truth = {Table1Accelerometer(), noise};
  g.positions = sim::MakePositionSet("six");
  g.reference = kGravity;
  g.samples_per_position = kSamples;
  g.sample_rate_hz = 819.2;
  g.transition_s = 10.0;
  const sim::Generator generator(g);
  const std::vector<int> samples(6, kSamples);
  Design design{.directions = sim::NominalDirections(g.positions, kGravity, false),
                .K = kGravity,
                .sigma = kSigma,
                .samples_per_position = kSamples};
  design.covariance = PositionCovariance(
      sim::PositionMeanCovariance({noise, g.sample_rate_hz, g.transition_s}, samples));
  const ParamVector std = SixPositionCovariance(design)->diagonal().cwiseSqrt();
  std::vector<StaticObservation> obs(6);
  sim::GeneratorWorkspace ws;
  ParamVector squared = ParamVector::Zero();
  for (int t = 0; t < kTrials; ++t) {
    generator.Generate(3, static_cast<std::uint64_t>(t), obs, ws);
    const Estimate e = SolveSixPosition(obs, kGravity);
    ASSERT_TRUE(e.ok()) << e.message;
    squared += (e.xi - Table1Accelerometer().xi()).cwiseAbs2();
  }
  for (int j = kSfX; j <= kBiasZ; ++j) {
    const double rms = std::sqrt(squared[j] / kTrials);
    EXPECT_NEAR(rms / std[j], 1.0, 5.0 / std::sqrt(2.0 * kTrials))
        << ParamName(j) << ": rms " << NumberText(rms) << ", std " << NumberText(std[j]);
  }
}

TEST(SixPositionCovariance, IsNothingWithoutEveryFace) {
  std::vector<Eigen::Vector3d> five = FaceDirections();
  five.pop_back();  // no -z
  five.push_back(Eigen::Vector3d(0.0, 1.0, 1.0).normalized());
  const Design design{
      .directions = five, .K = kGravity, .sigma = kSigma, .samples_per_position = 10};
  EXPECT_FALSE(SixPositionCovariance(design).has_value());
  const Design empty{.directions = {}, .K = kGravity, .sigma = kSigma};
  ExpectInvalidArgument([&] { SixPositionCovariance(empty); }, "Design.directions");
}

}  // namespace
}  // namespace mpcal::estimators::testing
