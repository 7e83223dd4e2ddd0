// SPDX-License-Identifier: BSD-3-Clause
// The full weight of a log's fit: the random walk from the initial stretch and the
// covariance of the intervals' means (experiments/calibration/drift_weight.h).
#include "experiments/calibration/drift_weight.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mpcal::experiments::testing {
namespace {

// Jittered times at ~100 Hz (+-2 ms), from a fixed-seed generator.
std::vector<double> JitteredTimes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.002, 0.002);
  std::vector<double> t(n);
  for (std::size_t k = 0; k < n; ++k)
    t[k] = 5.0 + 0.01 * static_cast<double>(k) + jitter(rng);
  return t;
}

LogInterval Interval(std::size_t begin, std::size_t end) {
  LogInterval in;
  in.begin = begin;
  in.end = end;
  in.samples = end - begin;
  return in;
}

// The definition, pair by pair: (1 / (N_i N_j)) sum_k sum_l [delta_kl sigma^2 +
// K^2 min(t_k, t_l)], times from the log's first sample. Both sides sum the same
// ~N^2 non-negative terms in other orders: 1e-12 relative.
TEST(DriftWeight, IntervalCovarianceIsTheDefinition) {
  const std::vector<double> t = JitteredTimes(400, 3);
  const std::vector<LogInterval> intervals = {Interval(10, 40), Interval(41, 42),
                                              Interval(100, 180), Interval(300, 399)};
  const std::vector<std::size_t> used = {0, 2, 3};  // interval 1 left out
  const double sigma = 0.05, K = 0.003;
  const Eigen::MatrixXd C = IntervalMeanCovariance(t, intervals, used, sigma, K);
  ASSERT_EQ(C.rows(), 3);
  EXPECT_EQ(C, C.transpose());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const LogInterval& a = intervals[used[static_cast<std::size_t>(i)]];
      const LogInterval& b = intervals[used[static_cast<std::size_t>(j)]];
      double sum = 0.0;
      for (std::size_t k = a.begin; k < a.end; ++k) {
        for (std::size_t l = b.begin; l < b.end; ++l) {
          sum +=
              K * K * std::min(t[k] - t[0], t[l] - t[0]) + (k == l ? sigma * sigma : 0.0);
        }
      }
      const double expected = sum / static_cast<double>(a.samples * b.samples);
      EXPECT_NEAR(C(i, j), expected, 1e-12 * expected) << i << ", " << j;
    }
  }
}

TEST(DriftWeight, OverlappingOrBadIntervalsAreRefused) {
  const std::vector<double> t = JitteredTimes(100, 1);
  const std::vector<LogInterval> overlapping = {Interval(0, 50), Interval(40, 60)};
  EXPECT_THROW(IntervalMeanCovariance(t, overlapping, {0, 1}, 0.1, 0.0),
               std::invalid_argument);
  const std::vector<LogInterval> beyond = {Interval(90, 120)};
  EXPECT_THROW(IntervalMeanCovariance(t, beyond, {0}, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(IntervalMeanCovariance(t, {Interval(0, 5)}, {0}, -1.0, 0.0),
               std::invalid_argument);
}

// White noise sigma per sample and a random walk K at 100 Hz, every axis its own.
std::vector<Eigen::Vector3d> WhiteAndWalk(const std::vector<double>& t, double sigma,
                                          double K, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;
  std::vector<Eigen::Vector3d> y(t.size());
  Eigen::Vector3d walk = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k > 0) {
      for (int a = 0; a < 3; ++a) walk[a] += K * std::sqrt(t[k] - t[k - 1]) * z(rng);
    }
    for (int a = 0; a < 3; ++a) y[k][a] = 9.8 * (a == 2) + walk[a] + sigma * z(rng);
  }
  return y;
}

// A long stretch (2000 s, three axes): the Allan fit recovers N = sigma / sqrt(fs)
// and K. Tolerances from the fit's sampling error: the white level rests on the
// short-tau points (edf ~1e5: well under 1 %), K on the few long-tau ones (edf ~3-6
// per axis at tau ~ 1000 s, pooled over three axes with the shorter ones: ~10 %);
// 5 % and 25 % are about 3 of those standard errors.
TEST(DriftWeight, TheAllanFitRecoversWhiteNoiseAndRandomWalk) {
  const std::vector<double> t = JitteredTimes(200000, 7);
  const double sigma = 0.046, K = 0.003;
  const std::vector<Eigen::Vector3d> y = WhiteAndWalk(t, sigma, K, 11);
  const RandomWalkFit fit = FitRandomWalk(t, y, y.size());
  EXPECT_NEAR(fit.white_density, sigma / std::sqrt(100.0), 0.05 * sigma / 10.0);
  EXPECT_NEAR(fit.random_walk, K, 0.25 * K);
  EXPECT_GT(fit.points, 30);
  // Without the walk, K is at the level the white noise leaves: far below.
  const RandomWalkFit white = FitRandomWalk(t, WhiteAndWalk(t, sigma, 0.0, 12), y.size());
  EXPECT_LT(white.random_walk, 0.1 * K);
}

TEST(DriftWeight, ANoiseFreeStretchHasNoWalk) {
  const std::vector<double> t = JitteredTimes(1000, 2);
  const std::vector<Eigen::Vector3d> y(t.size(), Eigen::Vector3d(0.0, 0.0, 9.8));
  const RandomWalkFit fit = FitRandomWalk(t, y, y.size());
  EXPECT_EQ(fit.random_walk, 0.0);
  EXPECT_EQ(fit.points, 0);
  EXPECT_THROW(FitRandomWalk(t, y, 3), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments::testing
