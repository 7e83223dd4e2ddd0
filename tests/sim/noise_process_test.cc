// SPDX-License-Identifier: BSD-3-Clause
#include "sim/noise_process.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/generator.h"
#include "sim/normal.h"
#include "tests/sim/test_util.h"

namespace mpcal::sim::testing {
namespace {

using estimators::CalibrationModel;
using estimators::StaticObservation;

// ----------------------------------------------------------------------------------
// The window law

// M and L as explicit linear combinations of x_0 and the innovations w_1..w_n,
// summed term by term: the definition, with no algebra.
WindowLaw BruteForceWindow(const LinearStep& step, int samples) {
  const int n = samples - 1;
  std::vector<double> m_coef(static_cast<std::size_t>(n + 1), 0.0);  // over w_1..w_n
  std::vector<double> l_coef(static_cast<std::size_t>(n + 1), 0.0);
  WindowLaw w;
  w.mean_gain = 0.0;
  for (int k = 0; k <= n; ++k) {
    w.mean_gain += std::pow(step.phi, k) / samples;
    for (int j = 1; j <= k; ++j) {
      m_coef[static_cast<std::size_t>(j)] += std::pow(step.phi, k - j) / samples;
    }
  }
  w.last_gain = std::pow(step.phi, n);
  for (int j = 1; j <= n; ++j)
    l_coef[static_cast<std::size_t>(j)] = std::pow(step.phi, n - j);
  w.var_mean = w.cov = w.var_last = 0.0;
  for (int j = 1; j <= n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    w.var_mean += step.variance * m_coef[i] * m_coef[i];
    w.cov += step.variance * m_coef[i] * l_coef[i];
    w.var_last += step.variance * l_coef[i] * l_coef[i];
  }
  return w;
}

void ExpectRelativelyNear(double actual, double expected, double tolerance,
                          const std::string& what) {
  EXPECT_NEAR(actual, expected, tolerance * std::max(std::abs(expected), 1e-300)) << what;
}

// Term-by-term sums of at most 50 terms: each differs from the composition's result
// by a few ulps per term; 1e-12 leaves a wide margin.
TEST(WindowLawTest, MatchesTheDefinitionTermByTerm) {
  for (double phi : {0.3, 0.9, 0.999, 1.0}) {
    for (int samples : {1, 2, 3, 7, 50}) {
      const LinearStep step{phi, 0.7};
      const WindowLaw w = MakeWindowLaw(step, samples);
      const WindowLaw b = BruteForceWindow(step, samples);
      const std::string what =
          "phi " + std::to_string(phi) + " N " + std::to_string(samples);
      ExpectRelativelyNear(w.mean_gain, b.mean_gain, 1e-12, what + " mean_gain");
      ExpectRelativelyNear(w.last_gain, b.last_gain, 1e-12, what + " last_gain");
      EXPECT_NEAR(w.var_mean, b.var_mean, 1e-12 * std::max(b.var_mean, 1e-300)) << what;
      EXPECT_NEAR(w.cov, b.cov, 1e-12 * std::max(b.cov, 1e-300)) << what;
      EXPECT_NEAR(w.var_last, b.var_last, 1e-12 * std::max(b.var_last, 1e-300)) << what;
      // The Cholesky factor reproduces the covariance (N = 2 is singular: l22 = 0
      // up to rounding).
      EXPECT_NEAR(w.l11 * w.l11, w.var_mean, 1e-14 * (w.var_mean + 1e-300)) << what;
      EXPECT_NEAR(w.l11 * w.l21, w.cov, 1e-14 * (w.cov + 1e-300)) << what;
      EXPECT_NEAR(w.l21 * w.l21 + w.l22 * w.l22, w.var_last,
                  1e-12 * (w.var_last + 1e-300))
          << what;
    }
  }
}

// The closed forms of noise_process.h at N = 4100, where dt/tau >= 1e-2 keeps their
// cancellation to a factor (n dt/tau)^-2 <= 1/1600 of the terms: 1e-10 relative.
TEST(WindowLawTest, GaussMarkovMatchesTheClosedForms) {
  constexpr int kN = 4100;
  constexpr double kSigma = 0.3;
  for (double a : {1e-2, 1e-1, 1.0, 5.0}) {  // dt / tau
    const LinearStep step = GaussMarkovStep(kSigma, 1.0, a);
    const double phi = step.phi, v = step.variance, s2 = kSigma * kSigma;
    ASSERT_NEAR(v, s2 * (1 - phi * phi), 1e-15);
    const double n = kN - 1;
    const double pn = std::pow(phi, n), pN = std::pow(phi, kN);
    const double mean_gain = (1 - pN) / (kN * (1 - phi));
    const double var_last = s2 * (1 - pn * pn);
    const double cov = s2 * (1 - pn) * (1 - pN) / (kN * (1 - phi));
    const double bracket =
        n - 2 * phi * (1 - pn) / (1 - phi) + phi * phi * (1 - pn * pn) / (1 - phi * phi);
    const double var_mean = v / (double(kN) * kN * (1 - phi) * (1 - phi)) * bracket;
    const WindowLaw w = MakeWindowLaw(step, kN);
    const std::string what = "dt/tau " + std::to_string(a);
    ExpectRelativelyNear(w.mean_gain, mean_gain, 1e-10, what);
    ExpectRelativelyNear(w.last_gain, pn, 1e-10, what);
    ExpectRelativelyNear(w.var_last, var_last, 1e-10, what);
    ExpectRelativelyNear(w.cov, cov, 1e-10, what);
    ExpectRelativelyNear(w.var_mean, var_mean, 1e-10, what);
  }
}

TEST(WindowLawTest, RandomWalkMatchesTheClosedForms) {
  constexpr int kN = 4100;
  const LinearStep step = RandomWalkStep(0.02, 1.0 / 819.2);
  const double v = step.variance, n = kN - 1;
  const WindowLaw w = MakeWindowLaw(step, kN);
  EXPECT_EQ(w.mean_gain, 1.0);
  EXPECT_EQ(w.last_gain, 1.0);
  ExpectRelativelyNear(w.var_last, v * n, 1e-13, "var_last");
  ExpectRelativelyNear(w.cov, v * n * (n + 1) / (2 * kN), 1e-13, "cov");
  ExpectRelativelyNear(w.var_mean, v * n * (n + 1) * (2 * n + 1) / (6.0 * kN * kN), 1e-13,
                       "var_mean");
}

// tau = 1e12 dt: the closed form of var_mean would lose all its digits (terms ~4000,
// sum ~4000 (4100e-12)^2 / 3). The composition stays exact: the GM window is the
// random walk's with the same step variance up to O(n dt / tau) = 4e-9.
TEST(WindowLawTest, StaysAccurateWhenTheWindowIsShortAgainstTau) {
  constexpr int kN = 4100;
  const LinearStep gm{std::exp(-1e-12), 1.0};
  const WindowLaw w = MakeWindowLaw(gm, kN);
  const WindowLaw rw = MakeWindowLaw(LinearStep{1.0, 1.0}, kN);
  ExpectRelativelyNear(w.var_mean, rw.var_mean, 1e-7, "var_mean");
  ExpectRelativelyNear(w.cov, rw.cov, 1e-7, "cov");
  ExpectRelativelyNear(w.var_last, rw.var_last, 1e-7, "var_last");
  EXPECT_GT(w.l22, 0.0);
}

TEST(WindowLawTest, RejectsBadArgumentsAndAcceptsPhiZero) {
  EXPECT_THROW(MakeWindowLaw(LinearStep{0.5, 1.0}, 0), std::invalid_argument);
  EXPECT_THROW(MakeWindowLaw(LinearStep{-0.1, 1.0}, 5), std::invalid_argument);
  // tau << dt: phi = exp(-dt/tau) underflows to 0 and the samples are independent.
  const WindowLaw white = MakeWindowLaw(GaussMarkovStep(2.0, 1e-6, 1.0), 5);
  EXPECT_EQ(white.mean_gain, 0.2);
  EXPECT_DOUBLE_EQ(white.var_mean, 4.0 * 4 / 25);
  EXPECT_EQ(white.last_gain, 0.0);
  EXPECT_EQ(white.var_last, 4.0);
  EXPECT_THROW(MakeWindowLaw(LinearStep{1.5, 1.0}, 5), std::invalid_argument);
  EXPECT_THROW(MakeWindowLaw(LinearStep{0.5, -1.0}, 5), std::invalid_argument);
}

// A process has the law of each window size it is made for, in that order, and
// none for none (raw samples need no law).
TEST(WindowLawTest, AProcessHasOneLawPerWindowSize) {
  NoiseModel noise;
  noise.bias_instability_sigma = 0.02;
  noise.bias_instability_tau_s = 2.0;
  noise.random_walk_per_sqrt_s = 0.03;
  const std::vector<int> sizes = {1, 64, 4100};
  const SampleNoise s = MakeSampleNoise(noise, 100.0, 0.5, sizes);
  for (const CorrelatedProcess* p : {&s.bias, &s.walk}) {
    ASSERT_EQ(p->windows.size(), sizes.size());
    for (std::size_t j = 0; j < sizes.size(); ++j) {
      const WindowLaw expected = MakeWindowLaw(p->sample, sizes[j]);
      EXPECT_EQ(p->windows[j].var_mean, expected.var_mean) << sizes[j];
      EXPECT_EQ(p->windows[j].l22, expected.l22) << sizes[j];
    }
  }
  EXPECT_TRUE(MakeSampleNoise(noise, 100.0, 0.5, {}).bias.windows.empty());
}

// ----------------------------------------------------------------------------------
// Aggregate against raw against the covariance of the continuous processes

constexpr double kReference = 9.80665;

CalibrationModel Sensor() {
  return CalibrationModel::FromParts(Eigen::Vector3d(5e-4, -3e-4, 4e-4),
                                     Eigen::Vector3d(0.02, -0.015, 0.01),
                                     Eigen::Vector3d(8e-4, -5e-4, 7e-4));
}

GeneratorOptions Options(const NoiseModel& noise, NoiseGeneration mode, double fs,
                         double transition_s, int samples) {
  GeneratorOptions o;
  o.truth.model = Sensor();
  o.truth.noise = noise;
  o.positions = MakePositionSet("six");
  o.reference = kReference;
  o.samples_per_position = samples;
  o.mode = mode;
  o.sample_rate_hz = fs;
  o.transition_s = transition_s;
  return o;
}

// N_i of position i: positions.samples[i], else samples_per_position.
int SamplesAt(const GeneratorOptions& o, int i) {
  return o.positions.samples.empty() ? o.samples_per_position
                                     : o.positions.samples[static_cast<std::size_t>(i)];
}

// The time of the first sample of position i: the windows before it and a gap of
// T after each, sum_{j < i} (N_j dt + T).
double StartOf(const GeneratorOptions& o, int i) {
  double start = 0.0;
  for (int j = 0; j < i; ++j)
    start += SamplesAt(o, j) / o.sample_rate_hz + o.transition_s;
  return start;
}

// Cov(mean_i, mean_j) of one axis from the covariance functions of the processes
// at the sample times t(i, k) = StartOf(i) + k dt, k < N_i (the last sample of a
// position is dt + T before the first of the next): white sigma^2 delta,
// Gauss-Markov sigma_b^2 exp(-|t - t'| / tau), random walk K^2 min(t, t'), turn-on
// sigma_on^2. A double sum over the samples: independent of the generator's algebra.
double TheoryCov(const GeneratorOptions& o, int i, int j) {
  const NoiseModel& noise = o.truth.noise;
  const int n_i = SamplesAt(o, i), n_j = SamplesAt(o, j);
  const double dt = 1.0 / o.sample_rate_hz;
  const double start_i = StartOf(o, i), start_j = StartOf(o, j);
  double sum = 0.0;
  for (int k = 0; k < n_i; ++k) {
    for (int l = 0; l < n_j; ++l) {
      const double t1 = start_i + k * dt, t2 = start_j + l * dt;
      if (noise.bias_instability_sigma > 0) {
        sum += noise.bias_instability_sigma * noise.bias_instability_sigma *
               std::exp(-std::abs(t1 - t2) / noise.bias_instability_tau_s);
      }
      sum +=
          noise.random_walk_per_sqrt_s * noise.random_walk_per_sqrt_s * std::min(t1, t2);
    }
  }
  double cov = sum / (double(n_i) * n_j) + noise.turn_on_sigma * noise.turn_on_sigma;
  if (i == j) cov += noise.white_sigma * noise.white_sigma / n_i;
  return cov;
}

// Per position i over M trials and the 3 axes (n = 3 M independent draws of the
// same law): the mean and variance of e_i = mean_i - mu_i and the covariance of
// (e_i, e_{i+1}).
struct PositionStats {
  std::vector<double> mean, variance, next_cov;
};

PositionStats Collect(const GeneratorOptions& options, int trials) {
  const Generator g(options);
  const int p = g.num_visits();
  std::vector<Eigen::Vector3d> mu;
  for (const Eigen::Vector3d& u : options.positions.directions) {
    mu.push_back(options.truth.model.Forward(options.reference * u));
  }
  GeneratorWorkspace ws;
  std::vector<StaticObservation> out(static_cast<std::size_t>(p));
  std::vector<double> e;  // [trial][position][axis]
  e.reserve(static_cast<std::size_t>(trials) * p * 3);
  for (int t = 0; t < trials; ++t) {
    g.Generate(2024, static_cast<std::uint64_t>(t), out, ws);
    for (int i = 0; i < p; ++i) {
      for (int a = 0; a < 3; ++a) {
        e.push_back(out[static_cast<std::size_t>(i)].mean[a] -
                    mu[static_cast<std::size_t>(i)][a]);
      }
    }
  }
  const auto at = [&](int t, int i, int a) {
    return e[(static_cast<std::size_t>(t) * p + i) * 3 + a];
  };
  const double n = 3.0 * trials;
  PositionStats s;
  for (int i = 0; i < p; ++i) {
    double sum = 0;
    for (int t = 0; t < trials; ++t)
      for (int a = 0; a < 3; ++a) sum += at(t, i, a);
    s.mean.push_back(sum / n);
  }
  for (int i = 0; i < p; ++i) {
    double ss = 0, sc = 0;
    for (int t = 0; t < trials; ++t) {
      for (int a = 0; a < 3; ++a) {
        const double d = at(t, i, a) - s.mean[i];
        ss += d * d;
        if (i + 1 < p) sc += d * (at(t, i + 1, a) - s.mean[i + 1]);
      }
    }
    s.variance.push_back(ss / (n - 1));
    if (i + 1 < p) s.next_cov.push_back(sc / (n - 1));
  }
  return s;
}

// Tolerances: k = 4.5 standard errors of the statistic under the normal law, with
// n = 3 M draws: mean sqrt(V / n), variance V sqrt(2 / (n - 1)), covariance
// sqrt((V_i V_{i+1} + C^2) / (n - 1)); for aggregate - raw (independent), sqrt(2)
// times those. A false alarm per comparison has probability ~7e-6.
// counts: N_i of each of the six positions (positions.samples); empty: `samples`
// for every one.
void ExpectAggregateRawAndTheoryAgree(const NoiseModel& noise, double fs,
                                      double transition_s, int samples, int trials,
                                      const std::vector<int>& counts = {}) {
  constexpr double kK = 4.5;
  GeneratorOptions agg_options =
      Options(noise, NoiseGeneration::kAggregate, fs, transition_s, samples);
  agg_options.positions.samples = counts;
  GeneratorOptions raw_options = agg_options;
  raw_options.mode = NoiseGeneration::kRaw;
  const PositionStats agg = Collect(agg_options, trials);
  const PositionStats raw = Collect(raw_options, trials);
  const double n = 3.0 * trials;
  const int p = static_cast<int>(agg.mean.size());
  for (int i = 0; i < p; ++i) {
    const double v = TheoryCov(agg_options, i, i);
    const double se_mean = std::sqrt(v / n), se_var = v * std::sqrt(2.0 / (n - 1));
    const std::string at = "position " + std::to_string(i);
    for (const PositionStats* s : {&agg, &raw}) {
      const std::string mode = s == &agg ? " aggregate" : " raw";
      EXPECT_NEAR(s->mean[i], 0.0, kK * se_mean) << at << mode;
      EXPECT_NEAR(s->variance[i], v, kK * se_var) << at << mode << " variance";
    }
    EXPECT_NEAR(agg.mean[i] - raw.mean[i], 0.0, kK * std::sqrt(2.0) * se_mean) << at;
    EXPECT_NEAR(agg.variance[i] - raw.variance[i], 0.0, kK * std::sqrt(2.0) * se_var)
        << at;
    if (i + 1 == p) continue;
    const double c = TheoryCov(agg_options, i, i + 1);
    const double se_cov =
        std::sqrt((v * TheoryCov(agg_options, i + 1, i + 1) + c * c) / (n - 1));
    EXPECT_NEAR(agg.next_cov[i], c, kK * se_cov) << at << " aggregate cov";
    EXPECT_NEAR(raw.next_cov[i], c, kK * se_cov) << at << " raw cov";
    EXPECT_NEAR(agg.next_cov[i] - raw.next_cov[i], 0.0, kK * std::sqrt(2.0) * se_cov)
        << at;
  }
}

// Every process at once: white, Gauss-Markov (tau = 2 s), random walk, turn-on bias.
NoiseModel Everything() {
  NoiseModel noise;
  noise.white_sigma = 0.05;
  noise.bias_instability_sigma = 0.02;
  noise.bias_instability_tau_s = 2.0;
  noise.random_walk_per_sqrt_s = 0.03;
  noise.turn_on_sigma = 0.01;
  return noise;
}

// Six positions of N = 64 samples at 100 Hz (a window of 0.64 s): the processes'
// times are comparable with the window and the gaps, so the position means are
// visibly correlated and the random walk's variance grows along the trial.
constexpr int kTrials = 20000;

TEST(AggregateVsRawTest, GaussMarkovAlone) {
  NoiseModel noise;
  noise.bias_instability_sigma = 0.02;
  noise.bias_instability_tau_s = 0.5;
  ExpectAggregateRawAndTheoryAgree(noise, 100.0, 0.25, 64, kTrials);
  ExpectAggregateRawAndTheoryAgree(noise, 100.0, 0.0, 64, kTrials);  // back to back
}

// tau = 50 s against a 0.64 s window: the regime where the closed form of the
// window's variance would cancel.
TEST(AggregateVsRawTest, GaussMarkovWithLongCorrelationTime) {
  NoiseModel noise;
  noise.bias_instability_sigma = 0.02;
  noise.bias_instability_tau_s = 50.0;
  noise.white_sigma = 0.01;
  ExpectAggregateRawAndTheoryAgree(noise, 100.0, 1.0, 64, kTrials);
}

TEST(AggregateVsRawTest, RandomWalkAlone) {
  NoiseModel noise;
  noise.random_walk_per_sqrt_s = 0.05;
  ExpectAggregateRawAndTheoryAgree(noise, 100.0, 0.25, 64, kTrials);
}

TEST(AggregateVsRawTest, AllProcessesWithTransitions) {
  ExpectAggregateRawAndTheoryAgree(Everything(), 100.0, 0.4, 64, kTrials);
}

// Windows of 1 to 200 samples (0.01 to 2 s, against tau = 2 s): each position's
// window law is that of its own N_i, and the time base moves with the windows.
// Two positions share N = 64, so one law serves both.
TEST(AggregateVsRawTest, AllProcessesWithACountPerPosition) {
  ExpectAggregateRawAndTheoryAgree(Everything(), 100.0, 0.4, 0, kTrials,
                                   {16, 64, 200, 1, 40, 64});
}

// ----------------------------------------------------------------------------------
// Turn-on bias, density, quantization, the series

std::vector<StaticObservation> Trial(const Generator& g, std::uint64_t seed,
                                     std::uint64_t trial) {
  GeneratorWorkspace ws;
  std::vector<StaticObservation> out(static_cast<std::size_t>(g.num_visits()));
  g.Generate(seed, trial, out, ws);
  return out;
}

TEST(TurnOnBiasTest, OneOffsetPerAxisAndTrialTheSameInBothModes) {
  NoiseModel noise;
  noise.turn_on_sigma = 0.01;
  const Generator agg(Options(noise, NoiseGeneration::kAggregate, 0.0, 0.0, 10));
  const Generator raw(Options(noise, NoiseGeneration::kRaw, 0.0, 0.0, 10));
  const auto a = Trial(agg, 5, 3), r = Trial(raw, 5, 3);
  double z[3];
  PreciseNormals(MakeRandomKey(5, 3), StreamId{0, 0, StreamTag::kTurnOnBias}, 0, z);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d mu =
        Sensor().Forward(kReference * agg.options().positions.directions[i]);
    EXPECT_EQ(a[i].mean, r[i].mean) << i;  // the same variates, the same arithmetic
    for (int axis = 0; axis < 3; ++axis) {
      // mean = mu + c rounded once: within an ulp of |mu| <= 10 (1.8e-15).
      EXPECT_NEAR(a[i].mean[axis] - mu[axis], 0.01 * z[axis], 4e-15) << i << " " << axis;
    }
    EXPECT_EQ(a[i].sigma, 0.0);  // the estimators' sigma is the white noise only
  }
}

TEST(WhiteDensityTest, GivesSigmaDensityTimesSqrtRate) {
  NoiseModel density;
  density.white_density_per_sqrt_hz = 0.01;
  NoiseModel sigma;
  sigma.white_sigma = 0.01 * std::sqrt(400.0);  // (W), the same rounding
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    const Generator d(Options(density, mode, 400.0, 0.0, 50));
    const Generator s(Options(sigma, mode, 400.0, 0.0, 50));
    EXPECT_EQ(d.white_sigma(), sigma.white_sigma);
    const auto a = Trial(d, 1, 2), b = Trial(s, 1, 2);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].mean, b[i].mean);
      EXPECT_EQ(a[i].sigma, sigma.white_sigma);
    }
  }
  EXPECT_EQ(WhiteSigmaPerSample(density, 819.2), 0.01 * std::sqrt(819.2));
  EXPECT_EQ(WhiteSigmaPerSample(sigma, 819.2), sigma.white_sigma);
}

std::vector<double> Series(const NoiseModel& noise, double fs, int axis, double reading,
                           std::size_t length, std::uint64_t seed = 8,
                           std::uint64_t trial = 1) {
  NoiseSeriesOptions o;
  o.noise = noise;
  o.sample_rate_hz = fs;
  o.axis = axis;
  o.true_reading = reading;
  std::vector<double> y(length);
  GenerateNoiseSeries(o, seed, trial, y);
  return y;
}

TEST(QuantizationTest, SeriesValuesAreMultiplesOfTheStep) {
  NoiseModel noise = Everything();
  noise.quantization_step = 0x1p-6;  // exact: y / q is then an exact integer
  for (double v : Series(noise, 100.0, 1, 9.80665, 5000)) {
    EXPECT_EQ(v / noise.quantization_step, std::round(v / noise.quantization_step)) << v;
  }
  // The ADIS16354 accelerometer LSB, 0.4672 mg, not a binary fraction: y is the
  // double nearest to an integer multiple k q, and k = round(y / q).
  noise.quantization_step = 0.4672e-3 * 9.80665;
  const double q = noise.quantization_step;
  for (double v : Series(noise, 100.0, 2, 9.80665, 5000))
    EXPECT_EQ(v, q * std::round(v / q));
}

TEST(QuantizationTest, RoundsToTheNearestStep) {
  NoiseModel noise;
  noise.white_sigma = 1e-9;  // far below q / 2 - 0.2 q: no sample crosses a boundary
  noise.quantization_step = 0.01;
  for (auto [reading, expected] :
       {std::pair{0.003, 0.0}, {0.007, 0.01}, {-0.007, -0.01}, {0.0249, 0.02}}) {
    for (double v : Series(noise, 10.0, 0, reading, 100))
      EXPECT_EQ(v, expected) << reading;
  }
}

TEST(QuantizationTest, RawMeansAverageQuantizedSamples) {
  NoiseModel noise = Everything();
  noise.quantization_step = 0.004;
  const Generator g(Options(noise, NoiseGeneration::kRaw, 100.0, 0.3, 64));
  for (const StaticObservation& o : Trial(g, 3, 9)) {
    for (int a = 0; a < 3; ++a) {
      const double k = o.mean[a] * 64 / noise.quantization_step;  // sum of integers
      EXPECT_NEAR(k, std::round(k), 1e-9 * std::abs(k)) << o.mean[a];
    }
  }
}

TEST(QuantizationTest, AggregateModeRefusesNamingTheField) {
  NoiseModel noise;
  noise.white_sigma = 0.1;
  noise.quantization_step = 0.004;
  const std::string message = InvalidArgumentMessage(
      [&] { Generator g(Options(noise, NoiseGeneration::kAggregate, 100.0, 0.0, 64)); });
  EXPECT_NE(message.find("GeneratorOptions.truth.noise.quantization_step = 0.004"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("quantization needs noise_generation: raw"), std::string::npos)
      << message;
}

// The series of an axis is raw mode's samples of that axis at the first position
// of a one-position trial: its mean is that position's mean (the two sum the same
// samples in another order: 1e-13 relative). 4999 samples: chunks of 2048 and
// axis offsets 4999 and 9998 that are not multiples of the 4 variates of a block.
TEST(NoiseSeriesTest, IsRawModesFirstPosition) {
  constexpr int kN = 4999;
  for (double q : {0.0, 0.004}) {
    NoiseModel noise = Everything();
    noise.quantization_step = q;
    GeneratorOptions o = Options(noise, NoiseGeneration::kRaw, 100.0, 0.0, kN);
    o.positions =
        MakePositionSet(std::vector<Eigen::Vector3d>{Eigen::Vector3d(0, 0.6, 0.8)});
    o.sensor = SensorKind::kGyroscope;
    o.reference = 0.5;
    const Generator g(o);
    const StaticObservation obs = Trial(g, 77, 4)[0];
    const Eigen::Vector3d mu =
        Sensor().Forward(0.5 * g.options().positions.directions[0]);
    for (int axis = 0; axis < 3; ++axis) {
      NoiseSeriesOptions so;
      so.sensor = SensorKind::kGyroscope;
      so.noise = noise;
      so.sample_rate_hz = 100.0;
      so.axis = axis;
      so.true_reading = mu[axis];
      std::vector<double> y(kN);
      GenerateNoiseSeries(so, 77, 4, y);
      double sum = 0;
      for (double v : y) sum += v;
      EXPECT_NEAR(sum / kN, obs.mean[axis], 1e-13 * std::abs(obs.mean[axis]))
          << "axis " << axis << " q " << q;
    }
  }
}

TEST(NoiseSeriesTest, RejectsBadOptions) {
  NoiseSeriesOptions o;
  o.noise.white_sigma = 1.0;
  o.sample_rate_hz = 100.0;
  std::vector<double> y(10), empty;
  EXPECT_EQ(InvalidArgumentMessage([&] { GenerateNoiseSeries(o, 1, 0, y); }), "");
  const auto message = [&](NoiseSeriesOptions bad, std::span<double> out) {
    return InvalidArgumentMessage([&] { GenerateNoiseSeries(bad, 1, 0, out); });
  };
  NoiseSeriesOptions bad = o;
  bad.axis = 3;
  EXPECT_NE(message(bad, y).find("NoiseSeriesOptions.axis = 3"), std::string::npos);
  bad = o;
  bad.sample_rate_hz = 0.0;
  EXPECT_NE(message(bad, y).find("NoiseSeriesOptions.sample_rate_hz = 0"),
            std::string::npos);
  bad = o;
  bad.noise.random_walk_per_sqrt_s = -1.0;
  EXPECT_NE(message(bad, y).find("NoiseSeriesOptions.noise.random_walk_per_sqrt_s = -1"),
            std::string::npos);
  EXPECT_NE(message(o, empty).find("out has 0 elements"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] {
              GenerateNoiseSeries(o, 1, std::uint64_t{1} << 32, y);
            }).find("trial"),
            std::string::npos);
}

// ----------------------------------------------------------------------------------
// Validation, determinism

TEST(NoiseValidationTest, BadNoiseOptionsThrowNamingTheField) {
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    NoiseModel noise;
    double fs;
    double transition_s;
    std::string expected;
  };
  const auto with = [](auto set) {
    NoiseModel n;
    n.white_sigma = 0.1;
    set(n);
    return n;
  };
  const std::vector<Case> cases = {
      {with([](NoiseModel& n) { n.white_density_per_sqrt_hz = 0.01; }), 100.0, 0.0,
       "GeneratorOptions.truth.noise.white_density_per_sqrt_hz = 0.01: give white_sigma "
       "or white_density_per_sqrt_hz, not both"},
      {with([](NoiseModel& n) { n.white_sigma = -1.0; }), 100.0, 0.0,
       "GeneratorOptions.truth.noise.white_sigma = -1: must be finite and >= 0"},
      {with([](NoiseModel& n) { n.bias_instability_sigma = 0.01; }), 100.0, 0.0,
       "GeneratorOptions.truth.noise.bias_instability_tau_s = 0: must be > 0 when "
       "bias_instability_sigma > 0"},
      {with([&](NoiseModel& n) { n.bias_instability_tau_s = kNan; }), 100.0, 0.0,
       "GeneratorOptions.truth.noise.bias_instability_tau_s = nan"},
      {with([](NoiseModel& n) { n.random_walk_per_sqrt_s = -2.0; }), 100.0, 0.0,
       "GeneratorOptions.truth.noise.random_walk_per_sqrt_s = -2"},
      {with([](NoiseModel& n) {
         n.turn_on_sigma = std::numeric_limits<double>::infinity();
       }),
       100.0, 0.0, "GeneratorOptions.truth.noise.turn_on_sigma = inf"},
      {with([](NoiseModel& n) { n.quantization_step = -0.5; }), 100.0, 0.0,
       "GeneratorOptions.truth.noise.quantization_step = -0.5"},
      {with([](NoiseModel& n) { n.random_walk_per_sqrt_s = 0.1; }), 0.0, 0.0,
       "GeneratorOptions.sample_rate_hz = 0: must be > 0 with a white noise density, a "
       "bias instability or a random walk"},
      {with([](NoiseModel&) {}), kNan, 0.0, "GeneratorOptions.sample_rate_hz = nan"},
      {with([](NoiseModel&) {}), 100.0, -1.0, "GeneratorOptions.transition_s"},
  };
  for (const Case& c : cases) {
    const std::string message = InvalidArgumentMessage([&] {
      Generator g(Options(c.noise, NoiseGeneration::kRaw, c.fs, c.transition_s, 10));
    });
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in '" << message << "'";
  }
  // Off processes need no rate; the white sigma alone never did.
  EXPECT_EQ(InvalidArgumentMessage([&] {
              Generator g(Options(with([](NoiseModel& n) { n.turn_on_sigma = 1.0; }),
                                  NoiseGeneration::kAggregate, 0.0, 3.0, 10));
            }),
            "");
}

bool SameBits(const std::vector<StaticObservation>& a,
              const std::vector<StaticObservation>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(a[i].mean.data(), b[i].mean.data(), sizeof(double) * 3) != 0) {
      return false;
    }
  }
  return a.size() == b.size();
}

TEST(NoiseDeterminismTest, TrialsDependOnlyOnSeedAndTrial) {
  NoiseModel noise = Everything();
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    if (mode == NoiseGeneration::kRaw) noise.quantization_step = 1e-3;
    const Generator g(Options(noise, mode, 100.0, 0.4, 64));
    const Generator again(Options(noise, mode, 100.0, 0.4, 64));
    GeneratorWorkspace shared;
    std::vector<std::vector<StaticObservation>> forward;
    for (std::uint64_t t = 0; t < 6; ++t) {
      std::vector<StaticObservation> out(6);
      g.Generate(11, t, out, shared);
      forward.push_back(out);
    }
    for (std::uint64_t t = 6; t-- > 0;) {
      EXPECT_TRUE(SameBits(forward[t], Trial(again, 11, t))) << "trial " << t;
    }
    EXPECT_FALSE(SameBits(forward[0], forward[1]));
  }
}

// Turning a process on leaves the other streams' variates alone: with the random
// walk added at a negligible K, the white-and-GM means move by ~K, not by O(sigma).
TEST(NoiseDeterminismTest, AddingAProcessKeepsTheOthersVariates) {
  NoiseModel base = Everything();
  base.random_walk_per_sqrt_s = 0.0;
  NoiseModel plus = base;
  plus.random_walk_per_sqrt_s = 1e-12;
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    const auto a = Trial(Generator(Options(base, mode, 100.0, 0.4, 64)), 4, 2);
    const auto b = Trial(Generator(Options(plus, mode, 100.0, 0.4, 64)), 4, 2);
    for (std::size_t i = 0; i < a.size(); ++i) {
      // |r| <= 8.6 K sqrt(t) over t < 6 s: < 3e-11, and rounding of ~10: 1e-14.
      EXPECT_LT((a[i].mean - b[i].mean).cwiseAbs().maxCoeff(), 1e-10) << i;
    }
  }
}

}  // namespace
}  // namespace mpcal::sim::testing
