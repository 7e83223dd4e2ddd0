// SPDX-License-Identifier: BSD-3-Clause
#include "sim/mean_covariance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/generator.h"
#include "sim/position_set.h"
#include "tests/sim/test_util.h"

namespace mpcal::sim::testing {
namespace {

// Bias instability, random walk and turn-on of comparable size, a gap of 0.3 s at
// fs = 50 Hz (dt = 0.02 s), tau = 0.5 s: every window and gap is of the order of
// the correlation time, so no term is negligible.
MeanCovarianceOptions DriftOptions() {
  MeanCovarianceOptions o;
  o.noise.white_sigma = 0.03;
  o.noise.bias_instability_sigma = 0.02;
  o.noise.bias_instability_tau_s = 0.5;
  o.noise.random_walk_per_sqrt_s = 0.01;
  o.noise.turn_on_sigma = 0.015;
  o.sample_rate_hz = 50.0;
  o.transition_s = 0.3;
  return o;
}

// The covariance of the means from the covariance of the samples themselves, pair
// by pair: sample k of position i is at time t_ik (the positions one after the
// other, dt between samples, dt + transition between positions), and
//   Cov(x(t), x(s)) = sigma_b^2 exp(-|t - s| / tau)    stationary GM from t = 0
//                   + K^2 min(t, s)                     RW with r(0) = 0
//                   + sigma_on^2 + sigma_d^2 [same sample].
// O((sum N_i)^2): the definition, no recursion.
Eigen::MatrixXd BruteForceCovariance(const MeanCovarianceOptions& o,
                                     const std::vector<int>& samples) {
  const double dt = 1.0 / o.sample_rate_hz;
  std::vector<std::vector<double>> times;
  double t = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i > 0) t += dt + o.transition_s;
    times.emplace_back();
    for (int k = 0; k < samples[i]; ++k) {
      if (k > 0) t += dt;
      times.back().push_back(t);
    }
  }
  const NoiseModel& n = o.noise;
  const auto count = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd C(count, count);
  for (Eigen::Index i = 0; i < count; ++i) {
    for (Eigen::Index j = 0; j < count; ++j) {
      double sum = 0.0;
      const auto& ti = times[static_cast<std::size_t>(i)];
      const auto& tj = times[static_cast<std::size_t>(j)];
      for (std::size_t k = 0; k < ti.size(); ++k) {
        for (std::size_t l = 0; l < tj.size(); ++l) {
          sum += n.bias_instability_sigma * n.bias_instability_sigma *
                     std::exp(-std::abs(ti[k] - tj[l]) / n.bias_instability_tau_s) +
                 n.random_walk_per_sqrt_s * n.random_walk_per_sqrt_s *
                     std::min(ti[k], tj[l]) +
                 (i == j && k == l ? n.white_sigma * n.white_sigma : 0.0);
        }
      }
      C(i, j) = sum / static_cast<double>(ti.size() * tj.size()) +
                n.turn_on_sigma * n.turn_on_sigma;
    }
  }
  return C;
}

// The recursion and the definition agree to rounding: each entry of the brute force
// is a sum of ~N_i N_j terms of a few roundings each (<= 1e3 terms here), the
// recursion's a few dozen; 1e-12 of the largest entry is above both by a factor
// of >= 10.
TEST(MeanCovarianceTest, EqualsTheCovarianceOfTheSamples) {
  const MeanCovarianceOptions o = DriftOptions();
  for (const std::vector<int>& samples :
       {std::vector<int>{1}, std::vector<int>{2, 2}, std::vector<int>{5, 1, 8, 3},
        std::vector<int>{20, 7, 13, 1, 30}}) {
    const Eigen::MatrixXd C = PositionMeanCovariance(o, samples);
    const Eigen::MatrixXd expected = BruteForceCovariance(o, samples);
    EXPECT_LE((C - expected).cwiseAbs().maxCoeff(),
              1e-12 * expected.cwiseAbs().maxCoeff())
        << "samples " << samples.size() << "\n"
        << C << "\n--\n"
        << expected;
    EXPECT_EQ(C, C.transpose());
  }
}

TEST(MeanCovarianceTest, WhiteNoiseAloneIsDiagonal) {
  MeanCovarianceOptions o;
  o.noise.white_density_per_sqrt_hz = 0.01;
  o.sample_rate_hz = 100.0;
  o.transition_s = 2.0;
  const std::vector<int> samples{4, 16, 64};
  EXPECT_FALSE(CorrelatesPositions(o.noise));
  const Eigen::MatrixXd C = PositionMeanCovariance(o, samples);
  const double sigma2 = 0.01 * 0.01 * 100.0;  // (0.01 sqrt(100))^2
  for (Eigen::Index i = 0; i < 3; ++i) {
    for (Eigen::Index j = 0; j < 3; ++j) {
      // sigma_d^2 / N: one product and one division (a rounding each) either way.
      if (i == j) {
        EXPECT_NEAR(C(i, i), sigma2 / samples[static_cast<std::size_t>(i)],
                    4e-16 * C(i, i));
      } else {
        EXPECT_EQ(C(i, j), 0.0);
      }
    }
  }
  EXPECT_TRUE(CorrelatesPositions(DriftOptions().noise));
}

// Aggregate mode draws the position means from this law: the sample covariance of
// M = 4000 trials' means (six positions, every axis) sits on C. For Gaussian data
// Var S_ij = (C_ii C_jj + C_ij^2) / (M - 1); tolerance k = 5 of those standard
// errors, over 21 x 3 entries (a false alarm per entry ~6e-7).
TEST(MeanCovarianceTest, AggregateModeDrawsTheMeansFromIt) {
  MeanCovarianceOptions o = DriftOptions();
  GeneratorOptions g;
  g.truth.noise = o.noise;
  g.positions = MakePositionSet("six");
  g.reference = 9.80665;
  g.samples_per_position = 40;
  g.sample_rate_hz = o.sample_rate_hz;
  g.transition_s = o.transition_s;
  g.mode = NoiseGeneration::kAggregate;
  const Generator generator(g);
  g.truth.noise = {};
  const Generator noise_free(g);
  GeneratorWorkspace ws;
  constexpr int kPositions = 6, kTrials = 4000;
  std::vector<estimators::StaticObservation> truth(kPositions), out(kPositions);
  noise_free.Generate(0, 0, truth, ws);
  const std::vector<int> samples(kPositions, 40);
  const Eigen::MatrixXd C = PositionMeanCovariance(o, samples);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::MatrixXd errors(kTrials, kPositions);
    for (int t = 0; t < kTrials; ++t) {
      generator.Generate(11, static_cast<std::uint64_t>(t), out, ws);
      for (int i = 0; i < kPositions; ++i) {
        errors(t, i) = out[static_cast<std::size_t>(i)].mean[axis] -
                       truth[static_cast<std::size_t>(i)].mean[axis];
      }
    }
    const Eigen::MatrixXd centred = errors.rowwise() - errors.colwise().mean();
    const Eigen::MatrixXd S = centred.transpose() * centred / (kTrials - 1.0);
    for (int i = 0; i < kPositions; ++i) {
      for (int j = 0; j <= i; ++j) {
        const double se =
            std::sqrt((C(i, i) * C(j, j) + C(i, j) * C(i, j)) / (kTrials - 1.0));
        EXPECT_NEAR(S(i, j), C(i, j), 5.0 * se)
            << "axis " << axis << " (" << i << ", " << j << ")";
      }
    }
  }
}

TEST(MeanCovarianceTest, BadInputsThrowNamingTheField) {
  const MeanCovarianceOptions o = DriftOptions();
  EXPECT_NE(
      InvalidArgumentMessage([&] { PositionMeanCovariance(o, {}); }).find("no positions"),
      std::string::npos);
  const std::vector<int> zero{3, 0};
  EXPECT_NE(InvalidArgumentMessage([&] {
              PositionMeanCovariance(o, zero);
            }).find("samples[1] = 0"),
            std::string::npos);
  MeanCovarianceOptions negative = o;
  negative.transition_s = -1.0;
  const std::vector<int> one{3};
  EXPECT_NE(InvalidArgumentMessage([&] {
              PositionMeanCovariance(negative, one);
            }).find("transition_s"),
            std::string::npos);
  MeanCovarianceOptions no_rate = o;
  no_rate.sample_rate_hz = 0.0;
  EXPECT_NE(InvalidArgumentMessage([&] {
              PositionMeanCovariance(no_rate, one);
            }).find("sample_rate_hz"),
            std::string::npos);
}

}  // namespace
}  // namespace mpcal::sim::testing
