// SPDX-License-Identifier: BSD-3-Clause
// The calibration solvers on the Table 1 design (26 positions): time per fit.
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include "estimators/base/units.h"
#include "estimators/bound/crlb.h"
#include "estimators/solvers/method.h"
#include "sim/generator.h"
#include "sim/mean_covariance.h"

namespace mpcal {
namespace {

constexpr double kGravity = kStandardGravityMps2;
constexpr double kDeg = kRadPerDeg;

// One noisy trial of the Table 1 accelerometer (sigma 4.7 mg, 4100 samples).
std::vector<estimators::StaticObservation> Table1Trial() {
  sim::GeneratorOptions options;
  options.truth.model = estimators::CalibrationModel::FromParts(
      Eigen::Vector3d::Constant(5e-4), Eigen::Vector3d::Constant(2e-3 * kGravity),
      Eigen::Vector3d::Constant(0.05 * kDeg));
  options.truth.noise.white_sigma = 4.7e-3 * kGravity;
  options.positions = sim::MakePositionSet("cube26");
  options.reference = kGravity;
  options.samples_per_position = 4100;
  const sim::Generator generator(options);
  std::vector<estimators::StaticObservation> obs(26);
  sim::GeneratorWorkspace workspace;
  generator.Generate(1, 0, obs, workspace);
  return obs;
}

void BM_GaussHelmertCube26(benchmark::State& state) {
  const auto obs = Table1Trial();
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimators::SolveGaussHelmertNorm(obs, kGravity));
  }
}
BENCHMARK(BM_GaussHelmertCube26);

// experiments/configs/drift.yaml's accelerometer: 4.7 mg white, 0.2 mg bias
// instability (100 s), 0.02 mg/sqrt(s) random walk, 10 s between positions.
estimators::PositionCovariance DriftCovariance() {
  sim::NoiseModel noise;
  noise.white_sigma = 4.7e-3 * kGravity;
  noise.bias_instability_sigma = 0.2e-3 * kGravity;
  noise.bias_instability_tau_s = 100.0;
  noise.random_walk_per_sqrt_s = 0.02e-3 * kGravity;
  const std::vector<int> samples(26, 4100);
  return estimators::PositionCovariance(
      sim::PositionMeanCovariance({noise, 819.2, 10.0}, samples));
}

// The full-weight fit (correlated_norm_positions.h) on the same trial.
void BM_GaussHelmertFullWeightCube26(benchmark::State& state) {
  const auto obs = Table1Trial();
  const estimators::PositionCovariance C = DriftCovariance();
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimators::SolveGaussHelmertNorm(obs, kGravity, C));
  }
}
BENCHMARK(BM_GaussHelmertFullWeightCube26);

void BM_KnownOrientationLsqCube26(benchmark::State& state) {
  const auto obs = Table1Trial();
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimators::SolveKnownOrientationLsq(obs, kGravity));
  }
}
BENCHMARK(BM_KnownOrientationLsqCube26);

// As the engine's trials call it: the variances only, no full inverse.
void BM_KnownOrientationLsqCube26Variances(benchmark::State& state) {
  const auto obs = Table1Trial();
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimators::SolveKnownOrientationLsq(
        obs, kGravity, estimators::CovarianceOutput::kVariances));
  }
}
BENCHMARK(BM_KnownOrientationLsqCube26Variances);

void BM_SixPositionCube26(benchmark::State& state) {
  const auto obs = Table1Trial();
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimators::SolveSixPosition(obs, kGravity));
  }
}
BENCHMARK(BM_SixPositionCube26);

void BM_CrlbNormCube26(benchmark::State& state) {
  const auto obs = Table1Trial();
  estimators::Design design{sim::MakePositionSet("cube26").directions, kGravity,
                            4.7e-3 * kGravity, 4100};
  const estimators::CalibrationModel truth;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        estimators::ComputeCrlb(estimators::Method::kNorm, truth, design));
  }
}
BENCHMARK(BM_CrlbNormCube26);

// The full-noise bound: the covariance of the means (sim) and A^T M^-1 A.
void BM_CrlbFullNoiseCube26(benchmark::State& state) {
  estimators::Design design{sim::MakePositionSet("cube26").directions, kGravity,
                            4.7e-3 * kGravity, 4100};
  const estimators::CalibrationModel truth;
  for (auto _ : state) {
    design.covariance = DriftCovariance();
    benchmark::DoNotOptimize(
        estimators::ComputeCrlb(estimators::Method::kNorm, truth, design));
  }
}
BENCHMARK(BM_CrlbFullNoiseCube26);

}  // namespace
}  // namespace mpcal
