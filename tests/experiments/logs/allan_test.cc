// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/allan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/noise_process.h"

namespace mpcal::experiments {
using sim::GenerateNoiseSeries;
using sim::NoiseModel;
using sim::NoiseSeriesOptions;
namespace {

// Statistical tolerances: k = 4.5 standard deviations. Var(ln avar) = 2 / edf for
// avar ~ avar_true chi^2_edf / edf (large edf), so the estimate's sd of ln adev is
// 1 / sqrt(2 edf). Seeds are fixed, never tuned.
constexpr double kK = 4.5;

std::vector<double> Series(const NoiseModel& noise, double fs, std::size_t length,
                           std::uint64_t seed, double reading = 0.0) {
  NoiseSeriesOptions o;
  o.noise = noise;
  o.sample_rate_hz = fs;
  o.true_reading = reading;
  std::vector<double> y(length);
  GenerateNoiseSeries(o, seed, 0, y);
  return y;
}

std::vector<AllanPoint> Adev(const std::vector<double>& y, double fs,
                             std::vector<std::int64_t> m, AllanNoise noise) {
  AllanOptions o;
  o.sample_rate_hz = fs;
  o.cluster_sizes = std::move(m);
  o.edf_noise = noise;
  return OverlappingAllanDeviation(y, o);
}

// Direct definition: half the mean square difference of adjacent m-averages,
// over every start j.
double BruteForceAvar(const std::vector<double>& y, std::int64_t m) {
  const auto n = static_cast<std::int64_t>(y.size());
  double sum = 0;
  std::int64_t terms = 0;
  for (std::int64_t j = 0; j + 2 * m <= n; ++j, ++terms) {
    double a = 0, b = 0;
    for (std::int64_t k = 0; k < m; ++k) {
      a += y[j + k];
      b += y[j + m + k];
    }
    const double d = (b - a) / static_cast<double>(m);
    sum += d * d;
  }
  return sum / (2.0 * static_cast<double>(terms));
}

TEST(AllanTest, AlternatingSeriesByHand) {
  // +1 -1 +1 ...: adjacent 1-averages differ by 2 (avar 2), 2-averages are all 0.
  std::vector<double> y;
  for (int k = 0; k < 8; ++k) y.push_back(k % 2 == 0 ? 1.0 : -1.0);
  const auto p = Adev(y, 2.0, {1, 2, 4}, AllanNoise::kWhiteFm);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p[0].deviation, std::sqrt(2.0));
  EXPECT_EQ(p[0].terms, 7);
  EXPECT_DOUBLE_EQ(p[0].tau_s, 0.5);
  EXPECT_NEAR(p[1].deviation, 0.0, 1e-15);
  EXPECT_EQ(p[1].terms, 5);
  EXPECT_NEAR(p[2].deviation, 0.0, 1e-15);
  EXPECT_EQ(p[2].terms, 1);
  EXPECT_EQ(p[2].edf, 1.0);  // a single term is exactly chi^2_1
}

// Against the direct definition on a series with a large offset (the mean is
// removed before the running sums): the two differ by rounding, ~1e-12 relative.
TEST(AllanTest, MatchesTheDirectDefinition) {
  NoiseModel noise;
  noise.white_sigma = 0.3;
  noise.random_walk_per_sqrt_s = 0.05;
  const std::vector<double> y = Series(noise, 10.0, 1001, 5, 1e3);
  const std::vector<std::int64_t> m = {1, 2, 3, 7, 64, 250, 500};
  const auto p = Adev(y, 10.0, m, AllanNoise::kWhiteFm);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const double expected = std::sqrt(BruteForceAvar(y, m[i]));
    EXPECT_NEAR(p[i].deviation, expected, 1e-9 * expected) << "m " << m[i];
    EXPECT_EQ(p[i].m, m[i]);
    EXPECT_EQ(p[i].terms, 1001 - 2 * m[i] + 1);
    EXPECT_DOUBLE_EQ(p[i].tau_s, static_cast<double>(m[i]) / 10.0);
  }
}

TEST(AllanTest, OctaveClusterSizes) {
  EXPECT_TRUE(OctaveClusterSizes(1).empty());
  EXPECT_EQ(OctaveClusterSizes(2), (std::vector<std::int64_t>{1}));
  EXPECT_EQ(OctaveClusterSizes(9), (std::vector<std::int64_t>{1, 2, 4}));
  EXPECT_EQ(OctaveClusterSizes(16), (std::vector<std::int64_t>{1, 2, 4, 8}));
  std::vector<double> y(100, 0.0);
  y[3] = 1.0;
  AllanOptions o;
  o.sample_rate_hz = 1.0;
  const auto p = OverlappingAllanDeviation(y, o);
  ASSERT_EQ(p.size(), 6u);  // 1 .. 32
  EXPECT_EQ(p.back().m, 32);
}

// Values of [Riley2008, Table 5] for N = 1023 samples (1024 phase points), m = 4,
// computed by hand from the printed formulas.
TEST(AllanTest, EdfFormulas) {
  EXPECT_NEAR(AllanEdf(1023, 4, AllanNoise::kWhiteFm), 353.97463768115944, 1e-9);
  EXPECT_NEAR(AllanEdf(1023, 4, AllanNoise::kFlickerFm), 316.2934362934363, 1e-9);
  EXPECT_NEAR(AllanEdf(1023, 1, AllanNoise::kFlickerFm), 888.8090882015063, 1e-9);
  EXPECT_NEAR(AllanEdf(1023, 4, AllanNoise::kRandomWalkFm), 253.5088254395213, 1e-9);
  for (AllanNoise noise :
       {AllanNoise::kWhiteFm, AllanNoise::kFlickerFm, AllanNoise::kRandomWalkFm}) {
    EXPECT_EQ(AllanEdf(2, 1, noise), 1.0);  // one term
    EXPECT_GE(AllanEdf(3, 1, noise), 1.0);  // never below one
    EXPECT_GE(AllanEdf(101, 50, noise), 1.0);
  }
  EXPECT_THROW(AllanEdf(10, 6, AllanNoise::kWhiteFm), std::invalid_argument);
  EXPECT_THROW(AllanEdf(1, 1, AllanNoise::kWhiteFm), std::invalid_argument);
}

TEST(AllanTest, ConfidenceIntervals) {
  NoiseModel noise;
  noise.white_sigma = 1.0;
  const std::vector<double> y = Series(noise, 1.0, 4096, 3);
  AllanOptions o;
  o.sample_rate_hz = 1.0;
  o.cluster_sizes = {1, 16, 1024, 2048};
  const auto narrow = OverlappingAllanDeviation(y, o);
  o.confidence = 0.99;
  const auto wide = OverlappingAllanDeviation(y, o);
  for (std::size_t i = 0; i < narrow.size(); ++i) {
    EXPECT_LT(narrow[i].lower, narrow[i].deviation);
    EXPECT_GT(narrow[i].upper, narrow[i].deviation);
    EXPECT_LT(wide[i].lower, narrow[i].lower);
    EXPECT_GT(wide[i].upper, narrow[i].upper);
  }
  // Large edf: the +-1 sigma interval is dev (1 -+ 1 / sqrt(2 edf)) to O(1/edf).
  const AllanPoint& p = narrow[0];
  const double half = 1.0 / std::sqrt(2.0 * p.edf);
  EXPECT_NEAR(p.lower / p.deviation, 1.0 - half, 2.0 / p.edf);
  EXPECT_NEAR(p.upper / p.deviation, 1.0 + half, 2.0 / p.edf);
}

// Coverage of the chi-square interval with the simple EDF: over 1000 independent
// series whose true Allan deviation is known in closed form, the share of 68.3 %
// intervals that contain it is 0.683 within k sqrt(p (1 - p) / 1000) = 0.066.
// White: avar = sigma^2 / m. Discrete random walk with step variance v:
// avar = v (2 m^2 + 1) / (6 m) (the m-average difference weights the steps by
// min(j, 2m - j), j = 1 .. 2m - 1).
TEST(AllanTest, IntervalsCoverTheTruth) {
  constexpr int kSeries = 1000;
  constexpr double p = 0.6826894921370859;
  struct Case {
    NoiseModel noise;
    std::int64_t m;
    AllanNoise type;
    double truth;
  };
  NoiseModel white, walk;
  white.white_sigma = 2.0;
  walk.random_walk_per_sqrt_s = 0.5;  // fs = 1: v = 0.25
  const std::vector<Case> cases = {
      {white, 8, AllanNoise::kWhiteFm, 2.0 / std::sqrt(8.0)},
      {walk, 16, AllanNoise::kRandomWalkFm, std::sqrt(0.25 * (2 * 256 + 1) / 96.0)},
  };
  for (const Case& c : cases) {
    int covered = 0;
    for (int s = 0; s < kSeries; ++s) {
      const auto point = Adev(Series(c.noise, 1.0, 512, 100 + s), 1.0, {c.m}, c.type)[0];
      covered += point.lower <= c.truth && c.truth <= point.upper;
    }
    EXPECT_NEAR(covered / double(kSeries), p, kK * std::sqrt(p * (1 - p) / kSeries))
        << "m " << c.m;
  }
}

// Least-squares slope of ln adev against ln tau, and a bound on its standard
// deviation valid for any correlation between the points: slope = sum w_i ln d_i
// with w_i = (l_i - mean l) / sum (l - mean l)^2, so sd <= sum |w_i| sd_i,
// sd_i = 1 / sqrt(2 edf_i).
struct Fit {
  double slope = 0.0;
  double sd_bound = 0.0;
};
Fit LogLogSlope(const std::vector<AllanPoint>& p,
                const std::vector<double>& theory = {}) {
  double mean_l = 0;
  for (const AllanPoint& q : p)
    mean_l += std::log(q.tau_s) / static_cast<double>(p.size());
  double sxx = 0;
  for (const AllanPoint& q : p) sxx += std::pow(std::log(q.tau_s) - mean_l, 2);
  Fit fit;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double w = (std::log(p[i].tau_s) - mean_l) / sxx;
    fit.slope += w * std::log(theory.empty() ? p[i].deviation : theory[i]);
    fit.sd_bound += std::abs(w) / std::sqrt(2.0 * p[i].edf);
  }
  return fit;
}

void ExpectNearTheory(const std::vector<AllanPoint>& p,
                      const std::vector<double>& theory) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(std::log(p[i].deviation / theory[i]), 0.0, kK / std::sqrt(2.0 * p[i].edf))
        << "m " << p[i].m << ": " << p[i].deviation << " vs " << theory[i];
  }
}

// White noise: adev = sigma / sqrt(tau fs), slope -1/2 [IEEE952]. 2^18 samples,
// m = 1 .. 64: edf from 1.7e5 to 6e3, the slope's tolerance k * bound ~ 0.01.
TEST(AllanSignatureTest, WhiteNoiseSlopeIsMinusOneHalf) {
  NoiseModel noise;
  noise.white_sigma = 0.05;
  const std::vector<double> y = Series(noise, 100.0, 1 << 18, 21);
  const auto p = Adev(y, 100.0, {1, 2, 4, 8, 16, 32, 64}, AllanNoise::kWhiteFm);
  std::vector<double> theory;
  for (const AllanPoint& q : p) theory.push_back(0.05 / std::sqrt(double(q.m)));
  const Fit fit = LogLogSlope(p);
  EXPECT_NEAR(fit.slope, -0.5, kK * fit.sd_bound);
  EXPECT_LT(kK * fit.sd_bound, 0.02);  // the test can tell -1/2 from its neighbours
  ExpectNearTheory(p, theory);
}

// Rate random walk under white noise: at long taus adev -> K sqrt(tau / 3), slope
// +1/2. White 1, K = 0.05 at 1 Hz: they cross at m = sqrt(3) / K = 35; over m =
// 256 .. 4096 the exact discrete avar = sigma^2 / m + K^2 (2 m^2 + 1) / (6 m) has
// a slope within 0.01 of 1/2. RW-FM edf 4000 .. 250: tolerance k * bound ~ 0.1.
TEST(AllanSignatureTest, RandomWalkSlopeIsPlusOneHalfAtLongTaus) {
  NoiseModel noise;
  noise.white_sigma = 1.0;
  noise.random_walk_per_sqrt_s = 0.05;
  const std::vector<double> y = Series(noise, 1.0, 1 << 20, 22);
  const auto p = Adev(y, 1.0, {256, 512, 1024, 2048, 4096}, AllanNoise::kRandomWalkFm);
  std::vector<double> theory;
  for (const AllanPoint& q : p) {
    const double m = static_cast<double>(q.m);
    theory.push_back(std::sqrt(1.0 / m + 0.05 * 0.05 * (2 * m * m + 1) / (6 * m)));
  }
  const Fit fit = LogLogSlope(p);
  const double theory_slope = LogLogSlope(p, theory).slope;
  EXPECT_NEAR(theory_slope, 0.5, 0.01);
  EXPECT_NEAR(fit.slope, theory_slope, kK * fit.sd_bound);
  EXPECT_LT(kK * fit.sd_bound, 0.15);
  ExpectNearTheory(p, theory);
}

// First-order Gauss-Markov, sigma_b = 1, tau_c = 50 s at 1 Hz. Its Allan variance
// (stationary autocovariance sigma_b^2 phi^|d|, phi = exp(-dt / tau_c)) is
//   avar(m) = Var(ybar) - Cov(ybar_1, ybar_2)
//           = (sigma_b^2 / m^2) [m + 2 sum_{d<m} (m - d) phi^d
//                                 - sum_{d=1}^{2m-1} min(d, 2m - d) phi^d],
// in continuous time (sigma_b^2 / x^2)(2x - 3 + 4 e^-x - e^-2x), x = tau / tau_c
// [IEEE952, Annex C]: a hump with maximum 0.6174 sigma_b at tau = 1.89 tau_c (here
// 0.61741 at m = 95), falling as sqrt(tau) below and 1/sqrt(tau) above. It is NOT
// the flat floor 0.664 B of the flicker (1/f) bias instability, whose Allan
// deviation is sqrt(2 ln 2 / pi) B = 0.664 B for every tau: a GM process has no
// floor, and its peak is 0.617 sigma_b, 7 % below 0.664. 2^21 samples; the RW-FM
// edf (the smallest of the three, so the widest tolerance: GM behaves like a
// random walk for tau << tau_c and like white FM for tau >> tau_c) gives at m = 95
// a tolerance of k / sqrt(2 edf) = 2.2 % — the 0.664 value is excluded.
TEST(AllanSignatureTest, GaussMarkovHumpPeaksAt0617SigmaNot0664) {
  constexpr double kTau = 50.0;
  NoiseModel noise;
  noise.bias_instability_sigma = 1.0;
  noise.bias_instability_tau_s = kTau;
  const std::vector<double> y = Series(noise, 1.0, 1 << 21, 23);
  const std::vector<std::int64_t> m = {12, 25, 50, 95, 200, 500};
  const auto p = Adev(y, 1.0, m, AllanNoise::kRandomWalkFm);
  const double phi = std::exp(-1.0 / kTau);
  const auto avar = [phi](std::int64_t c) {
    const auto size = static_cast<double>(c);
    double var = size, cov = 0;
    for (std::int64_t d = 1; d < c; ++d) {
      var += 2.0 * static_cast<double>(c - d) * std::pow(phi, static_cast<double>(d));
    }
    for (std::int64_t d = 1; d < 2 * c; ++d) {
      cov += static_cast<double>(std::min(d, 2 * c - d)) *
             std::pow(phi, static_cast<double>(d));
    }
    return (var - cov) / (size * size);
  };
  std::vector<double> theory;
  for (std::int64_t c : m) theory.push_back(std::sqrt(avar(c)));
  ExpectNearTheory(p, theory);
  // The hump: the theory's maximum over m = 1 .. 400 is at m = 95 = 1.89 tau_c and
  // is 0.6174 (the continuous value 0.61736 up to the sampling, dt / tau_c = 0.02).
  std::int64_t argmax = 1;
  for (std::int64_t c = 1; c <= 400; ++c) {
    if (avar(c) > avar(argmax)) argmax = c;
  }
  EXPECT_EQ(argmax, 95);
  EXPECT_NEAR(std::sqrt(avar(95)), 0.6174, 1e-4);
  const AllanPoint& peak = p[3];
  ASSERT_EQ(peak.m, 95);
  const double tolerance = kK / std::sqrt(2.0 * peak.edf);
  EXPECT_LT(tolerance, 0.03);
  EXPECT_GT(std::abs(std::log(peak.deviation / 0.664)), tolerance);
  EXPECT_GT(peak.deviation, p[2].deviation);  // rising below the peak ...
  EXPECT_GT(peak.deviation, p[4].deviation);  // ... falling above it
}

TEST(AllanTest, RejectsBadInput) {
  const std::vector<double> y = {1, 2, 3, 4, 5, 6};
  const auto message = [&](AllanOptions o, std::span<const double> data) {
    try {
      OverlappingAllanDeviation(data, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  AllanOptions o;
  o.sample_rate_hz = 1.0;
  EXPECT_EQ(message(o, y), "");
  AllanOptions bad = o;
  bad.sample_rate_hz = 0.0;
  EXPECT_NE(message(bad, y).find("sample_rate_hz"), std::string::npos);
  bad = o;
  bad.confidence = 1.0;
  EXPECT_NE(message(bad, y).find("confidence"), std::string::npos);
  bad = o;
  bad.cluster_sizes = {1, 4};
  EXPECT_NE(message(bad, y).find("cluster_sizes[1] = 4: must be in [1, N/2] = [1, 3]"),
            std::string::npos)
      << message(bad, y);
  EXPECT_NE(message(o, std::vector<double>{1.0}).find("at least 2 samples"),
            std::string::npos);
  std::vector<double> nan = y;
  nan[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(o, nan).find("y[4]"), std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments
