// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/allan_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/noise_process.h"

namespace mpcal::experiments {
namespace {

// k = 4.5 standard deviations of the fit's stated interval. The seed is fixed, never
// tuned.
constexpr double kK = 4.5;

std::vector<AllanPoint> AdevOf(const sim::NoiseModel& noise, double fs, std::size_t n,
                               std::uint64_t seed) {
  sim::NoiseSeriesOptions o;
  o.noise = noise;
  o.sample_rate_hz = fs;
  std::vector<double> y(n);
  sim::GenerateNoiseSeries(o, seed, 0, y);
  AllanOptions a;
  a.sample_rate_hz = fs;
  return OverlappingAllanDeviation(y, a);
}

// White noise N = 0.01 u/sqrt(Hz) and a rate random walk K = 1e-3 u/sqrt(s) at
// 100 Hz, 2^18 samples (the terms cross at tau = sqrt(3) N / K = 17 s, the record is
// 2621 s): the fit finds both within k of its interval, and no bias instability
// beyond k of its own; the interval is a few percent (the EDF of the short octaves
// is ~1e5, of the long ones a few).
TEST(AllanFit, RecoversWhiteNoiseAndRandomWalkWithinTheirIntervals) {
  constexpr double kN = 0.01, kRandomWalk = 1e-3, kFs = 100.0;
  sim::NoiseModel noise;
  noise.white_density_per_sqrt_hz = kN;
  noise.random_walk_per_sqrt_s = kRandomWalk;
  const std::size_t n = std::size_t{1} << 18;
  const AllanNoiseFit fit = FitAllanNoise(AdevOf(noise, kFs, n, 11), n);
  ASSERT_TRUE(fit.white.fitted);
  ASSERT_TRUE(fit.random_walk.fitted);
  EXPECT_NEAR(fit.white.value, kN, kK * fit.white.sigma);
  EXPECT_NEAR(fit.random_walk.value, kRandomWalk, kK * fit.random_walk.sigma);
  EXPECT_LT(fit.white.sigma, 0.01 * kN);
  EXPECT_LT(fit.random_walk.sigma, 0.3 * kRandomWalk);
  if (fit.instability.fitted) {
    EXPECT_LT(fit.instability.value, kK * fit.instability.sigma);
  }
}

// White noise alone: N within its interval, the other terms 0 or within k of it.
TEST(AllanFit, WhiteNoiseAloneLeavesTheOtherTermsNearZero) {
  sim::NoiseModel noise;
  noise.white_sigma = 0.5;  // at 50 Hz: N = 0.5 / sqrt(50)
  const std::size_t n = std::size_t{1} << 16;
  const AllanNoiseFit fit = FitAllanNoise(AdevOf(noise, 50.0, n, 3), n);
  ASSERT_TRUE(fit.white.fitted);
  EXPECT_NEAR(fit.white.value, 0.5 / std::sqrt(50.0), kK * fit.white.sigma);
  if (fit.random_walk.fitted) {
    EXPECT_LT(fit.random_walk.value, kK * fit.random_walk.sigma);
  }
}

// Too few points or a deviation not finite are refused; a constant axis (every
// deviation 0) fits nothing.
TEST(AllanFit, RefusesTooFewOrBadPointsAndFitsNothingToAConstant) {
  EXPECT_THROW(FitAllanNoise(std::vector<AllanPoint>(1), 4), std::invalid_argument);
  std::vector<AllanPoint> points(2);
  points[0] = {.m = 1, .tau_s = 1, .deviation = 1, .terms = 3, .edf = 2};
  points[1] = {.m = 2, .tau_s = 2, .deviation = std::nan(""), .terms = 1, .edf = 1};
  EXPECT_THROW(FitAllanNoise(points, 4), std::invalid_argument);
  points[0].deviation = points[1].deviation = 0.0;
  const AllanNoiseFit none = FitAllanNoise(points, 4);
  EXPECT_FALSE(none.white.fitted || none.instability.fitted || none.random_walk.fitted);
}

}  // namespace
}  // namespace mpcal::experiments
