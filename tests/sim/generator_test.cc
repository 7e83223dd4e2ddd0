// SPDX-License-Identifier: BSD-3-Clause
#include "sim/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <numbers>
#include <string>
#include <vector>

#include "tests/sim/test_util.h"

// Counts heap allocations of this test binary and their bytes, to check that a warm
// trial loop allocates nothing and a cold one little. Not inlined, so that GCC does
// not pair malloc with a delete-expression and warn (-Wmismatched-new-delete).
namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_allocated_bytes{0};
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_allocated_bytes.fetch_add(static_cast<long>(size), std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace mpcal::sim::testing {
namespace {

using estimators::CalibrationModel;
using estimators::StaticObservation;

// A sensor of Table 1's magnitude: SF 5e-4, bias 2 mg, angles 0.05 deg.
CalibrationModel TableOneAccelerometer() {
  const double mg = 9.80665e-3, deg = std::numbers::pi / 180;
  return CalibrationModel::FromParts(Eigen::Vector3d(5e-4, -3e-4, 4e-4),
                                     Eigen::Vector3d(2, -1.5, 1) * mg,
                                     Eigen::Vector3d(0.05, -0.03, 0.04) * deg);
}

GeneratorOptions Options(NoiseGeneration mode, double sigma, int samples) {
  GeneratorOptions o;
  o.truth.model = TableOneAccelerometer();
  o.truth.noise.white_sigma = sigma;
  o.positions = MakePositionSet("cube26");
  o.reference = 9.80665;
  o.samples_per_position = samples;
  o.mode = mode;
  return o;
}

std::vector<StaticObservation> Trial(const Generator& g, std::uint64_t seed,
                                     std::uint64_t trial, GeneratorWorkspace& ws) {
  std::vector<StaticObservation> out(static_cast<std::size_t>(g.num_visits()));
  g.Generate(seed, trial, out, ws);
  return out;
}

bool SameBits(const std::vector<StaticObservation>& a,
              const std::vector<StaticObservation>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(a[i].mean.data(), b[i].mean.data(), sizeof(double) * 3) != 0)
      return false;
  }
  return true;
}

TEST(GeneratorTest, NoiseFreeMeansAreTheForwardModelExactly) {
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    const Generator g(Options(mode, 0.0, 10));
    GeneratorWorkspace ws;
    const auto out = Trial(g, 1, 0, ws);
    const auto& directions = g.options().positions.directions;
    for (std::size_t i = 0; i < out.size(); ++i) {
      // sigma = 0: the noise term is exactly 0, so no rounding tolerance is needed.
      EXPECT_EQ(out[i].mean, TableOneAccelerometer().Forward(9.80665 * directions[i]))
          << i;
      EXPECT_EQ(out[i].sample_count, 10);
      EXPECT_EQ(out[i].sigma, 0.0);
      ASSERT_TRUE(out[i].direction.has_value());
      EXPECT_EQ(*out[i].direction, directions[i]);
    }
  }
}

// Standardised errors e = (mean - mu) / (sigma / sqrt N) of M trials x 26 positions
// x 3 axes, for one mode.
std::vector<double> StandardisedErrors(NoiseGeneration mode, int trials) {
  constexpr double kSigma = 0.05;
  constexpr int kSamples = 64;
  const Generator g(Options(mode, kSigma, kSamples));
  const Generator truth(Options(mode, 0.0, kSamples));
  GeneratorWorkspace ws;
  const auto mu = Trial(truth, 0, 0, ws);
  std::vector<double> e;
  for (int t = 0; t < trials; ++t) {
    const auto out = Trial(g, 42, static_cast<std::uint64_t>(t), ws);
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        e.push_back((out[i].mean[a] - mu[i].mean[a]) / (kSigma / std::sqrt(kSamples)));
      }
    }
  }
  return e;
}

double Mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double Variance(const std::vector<double>& x) {
  const double m = Mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

// Over M = 2000 trials both modes give position means with E = mu and
// Var = sigma^2 / N. With n = 2000 * 78 standardised errors, tolerances are k = 5
// standard errors: mean 1/sqrt(n), variance sqrt(2/n); for the difference of
// the two modes' (independent) statistics, sqrt(2) times those.
TEST(GeneratorTest, AggregateAndRawAgreeInDistribution) {
  constexpr double kK = 5.0;
  const std::vector<double> aggregate =
      StandardisedErrors(NoiseGeneration::kAggregate, 2000);
  const std::vector<double> raw = StandardisedErrors(NoiseGeneration::kRaw, 2000);
  const double n = static_cast<double>(aggregate.size());
  for (const auto* e : {&aggregate, &raw}) {
    EXPECT_NEAR(Mean(*e), 0.0, kK / std::sqrt(n));
    EXPECT_NEAR(Variance(*e), 1.0, kK * std::sqrt(2.0 / n));
  }
  EXPECT_NEAR(Mean(aggregate) - Mean(raw), 0.0, kK * std::sqrt(2.0 / n));
  EXPECT_NEAR(Variance(aggregate) - Variance(raw), 0.0, kK * std::sqrt(4.0 / n));
  // Each axis on its own (3 comparisons of 2000 * 26 errors per mode).
  for (const auto* e : {&aggregate, &raw}) {
    for (int a = 0; a < 3; ++a) {
      std::vector<double> axis;
      for (std::size_t j = static_cast<std::size_t>(a); j < e->size(); j += 3)
        axis.push_back((*e)[j]);
      const double m = static_cast<double>(axis.size());
      EXPECT_NEAR(Mean(axis), 0.0, kK / std::sqrt(m)) << "axis " << a;
      EXPECT_NEAR(Variance(axis), 1.0, kK * std::sqrt(2.0 / m)) << "axis " << a;
    }
  }
}

// Raw mode averages every one of the N samples of each axis: the mean equals mu +
// sigma * (1/N) sum of FastNormals variates axis * N .. axis * N + N - 1.
TEST(GeneratorTest, RawModeAveragesAllSamples) {
  constexpr int kSamples = 4100;
  constexpr double kSigma = 0.02;
  const Generator g(Options(NoiseGeneration::kRaw, kSigma, kSamples));
  const Generator truth(Options(NoiseGeneration::kRaw, 0.0, kSamples));
  GeneratorWorkspace ws;
  const auto mu = Trial(truth, 0, 0, ws);
  const auto out = Trial(g, 9, 4, ws);
  std::vector<float> z(3 * kSamples);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].sample_count, kSamples);
    EXPECT_EQ(out[i].sigma, kSigma);
    FastNormals(MakeRandomKey(9, 4),
                StreamId{static_cast<std::uint32_t>(i), 0, StreamTag::kWhiteRaw}, 0, z);
    for (int a = 0; a < 3; ++a) {
      double sum = 0;
      for (int n = 0; n < kSamples; ++n) sum += z[a * kSamples + n];
      // The same terms summed in another order: the sums differ by ~1e-12, which
      // sigma / N scales far below an ulp of mu ~ 10 (1.8e-15); 1e-14 is a few ulps.
      EXPECT_NEAR(out[i].mean[a], mu[i].mean[a] + kSigma * sum / kSamples, 1e-14)
          << i << " " << a;
    }
  }
}

// A set cancel flag stops raw generation before its next chunk of samples
// (GenerationCancelled); aggregate mode draws no samples and ignores it; a clear
// flag changes no bit.
TEST(GeneratorTest, ACancelFlagStopsRawGenerationAndChangesNoBit) {
  const Generator raw(Options(NoiseGeneration::kRaw, 0.1, 100000));
  std::atomic<bool> cancel{true};
  GeneratorWorkspace cancelled;
  cancelled.cancel = &cancel;
  std::vector<StaticObservation> out(static_cast<std::size_t>(raw.num_visits()));
  EXPECT_THROW(raw.Generate(3, 1, out, cancelled), GenerationCancelled);
  const Generator aggregate(Options(NoiseGeneration::kAggregate, 0.1, 100000));
  GeneratorWorkspace plain;
  EXPECT_TRUE(SameBits(Trial(aggregate, 3, 1, cancelled), Trial(aggregate, 3, 1, plain)));
  cancel.store(false);
  EXPECT_TRUE(SameBits(Trial(raw, 3, 1, cancelled), Trial(raw, 3, 1, plain)));
}

// A trial's own truth (a population's draw): the generator's truth given as the
// trial's gives Generate's bits, in both modes and with drift and a random rig; a
// different truth moves every mean by exactly the model's change, noise unchanged.
TEST(GeneratorTest, ATrialsOwnTruthKeepsTheNoiseBits) {
  for (const bool drift : {false, true}) {
    for (const NoiseGeneration mode :
         {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
      GeneratorOptions o = Options(mode, 0.02, 64);
      if (drift) {
        o.truth.noise.bias_instability_sigma = 1e-3;
        o.truth.noise.bias_instability_tau_s = 50;
        o.sample_rate_hz = 100;
        o.rig.pose_sigma_rad = 1e-3;
      }
      const Generator g(o);
      GeneratorWorkspace ws;
      std::vector<StaticObservation> own(static_cast<std::size_t>(g.num_visits()));
      g.Generate(4, 9, o.truth.model, own, ws);
      EXPECT_TRUE(SameBits(own, Trial(g, 4, 9, ws))) << drift;
      if (drift) continue;  // with the rig, the true inputs are drawn: compared above
      const CalibrationModel other = CalibrationModel::FromParts(
          Eigen::Vector3d(1e-3, 0, -2e-3), Eigen::Vector3d(0.01, 0.02, -0.03),
          Eigen::Vector3d(1e-3, 0, 0));
      g.Generate(4, 9, other, own, ws);
      const std::vector<StaticObservation> base = Trial(g, 4, 9, ws);
      for (std::size_t i = 0; i < own.size(); ++i) {
        const Eigen::Vector3d x = 9.80665 * g.nominal_directions()[i];
        const Eigen::Vector3d shift = other.Forward(x) - o.truth.model.Forward(x);
        EXPECT_LT((own[i].mean - base[i].mean - shift).norm(), 1e-12) << i;
      }
    }
  }
}

TEST(GeneratorTest, TrialsAreIndependentOfGenerationOrder) {
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    const Generator g(Options(mode, 0.1, 100));
    GeneratorWorkspace forward_ws, backward_ws;
    std::vector<std::vector<StaticObservation>> forward, backward(10);
    for (std::uint64_t t = 0; t < 10; ++t) forward.push_back(Trial(g, 3, t, forward_ws));
    for (std::uint64_t t = 10; t-- > 0;) backward[t] = Trial(g, 3, t, backward_ws);
    const Generator fresh(Options(mode, 0.1, 100));  // another generator, same options
    GeneratorWorkspace fresh_ws;
    for (std::uint64_t t = 0; t < 10; ++t) {
      EXPECT_TRUE(SameBits(forward[t], backward[t])) << "trial " << t;
      EXPECT_TRUE(SameBits(forward[t], Trial(fresh, 3, t, fresh_ws))) << "trial " << t;
    }
  }
}

TEST(GeneratorTest, TrialsSeedsAndSensorsDiffer) {
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    GeneratorOptions gyro_options = Options(mode, 0.1, 100);
    gyro_options.sensor = SensorKind::kGyroscope;
    const Generator accel(Options(mode, 0.1, 100)), gyro(gyro_options);
    GeneratorWorkspace ws;
    const auto base = Trial(accel, 3, 0, ws);
    const std::vector<std::vector<StaticObservation>> others = {
        Trial(accel, 3, 1, ws), Trial(accel, 4, 0, ws), Trial(gyro, 3, 0, ws)};
    for (const auto& other : others) {
      for (std::size_t i = 0; i < base.size(); ++i) {
        for (int a = 0; a < 3; ++a) EXPECT_NE(base[i].mean[a], other[i].mean[a]);
      }
    }
  }
}

// Every rig error on a gyroscope turning both ways: the draws live in the workspace.
TEST(GeneratorTest, WarmTrialLoopDoesNotAllocateWithRigErrors) {
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    GeneratorOptions o = Options(mode, 0.01, 4100);
    o.sensor = SensorKind::kGyroscope;
    o.reference = 0.5;
    o.sample_rate_hz = 819.2;
    o.rig = {.pose_sigma_rad = 1e-3,
             .both_directions = true,
             .rate_error = 1e-4,
             .rate_jitter_sigma = 1e-4,
             .latitude_rad = 0.98};
    const Generator g(o);
    ASSERT_EQ(g.num_visits(), 52);
    GeneratorWorkspace ws;
    std::vector<StaticObservation> out(52);
    g.Generate(1, 0, out, ws);  // warms the workspace
    const long before = g_allocations.load();
    for (std::uint64_t t = 1; t < 20; ++t) g.Generate(1, t, out, ws);
    EXPECT_EQ(g_allocations.load(), before);
  }
}

// The observations carry the input's nominal direction: -u_k for a table turning
// the other way, so that the known-orientation methods see the right sign.
TEST(GeneratorTest, ObservationsCarryTheSignedNominalDirection) {
  GeneratorOptions o = Options(NoiseGeneration::kAggregate, 0.0, 10);
  o.sensor = SensorKind::kGyroscope;
  o.reference = -0.5;
  const Generator g(o);
  GeneratorWorkspace ws;
  const auto out = Trial(g, 1, 0, ws);
  const auto& mounts = g.options().positions.directions;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(*out[i].direction, -mounts[i]);
    EXPECT_EQ(out[i].mean, TableOneAccelerometer().Forward(0.5 * -mounts[i]));
  }
}

TEST(GeneratorTest, WarmTrialLoopDoesNotAllocate) {
  for (bool all_processes : {false, true}) {
    for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
      GeneratorOptions o = Options(mode, 0.1, 4100);
      if (all_processes) {
        o.sample_rate_hz = 819.2;
        o.transition_s = 2.0;
        o.truth.noise.bias_instability_sigma = 0.01;
        o.truth.noise.bias_instability_tau_s = 30.0;
        o.truth.noise.random_walk_per_sqrt_s = 0.001;
        o.truth.noise.turn_on_sigma = 0.02;
        if (mode == NoiseGeneration::kRaw) o.truth.noise.quantization_step = 4.6e-3;
      }
      const Generator g(o);
      GeneratorWorkspace ws;
      std::vector<StaticObservation> out(26);
      g.Generate(1, 0, out, ws);  // warms the workspace
      const long before = g_allocations.load();
      for (std::uint64_t t = 1; t < 20; ++t) g.Generate(1, t, out, ws);
      EXPECT_EQ(g_allocations.load(), before) << "all processes " << all_processes;
    }
  }
}

// Raw mode's scratch does not grow with N: one position of N = 2^20 samples per
// axis with every process and quantization allocates at most a chunk of samples
// (RawSampler::kChunk doubles, 16 KB) on a cold workspace; whole-axis buffers
// would be 3 N floats per stream (12 MB each) and N doubles (8 MB).
TEST(GeneratorTest, RawScratchDoesNotGrowWithTheSampleCount) {
  GeneratorOptions o = Options(NoiseGeneration::kRaw, 0.1, 1 << 20);
  o.positions = MakePositionSet(std::vector<Eigen::Vector3d>{Eigen::Vector3d(0, 0, 1)});
  o.sample_rate_hz = 819.2;
  o.truth.noise.bias_instability_sigma = 0.01;
  o.truth.noise.bias_instability_tau_s = 30.0;
  o.truth.noise.random_walk_per_sqrt_s = 0.001;
  o.truth.noise.quantization_step = 4.6e-3;
  const Generator g(o);
  GeneratorWorkspace ws;
  std::vector<StaticObservation> out(1);
  const long before = g_allocated_bytes.load();
  g.Generate(1, 0, out, ws);
  EXPECT_LE(g_allocated_bytes.load() - before,
            static_cast<long>(RawSampler::kChunk * sizeof(double)));
}

// ---- A sample count per position -------------------------------------------------

// Aggregate white noise of position i is sigma / sqrt(N_i) times the variates
// 3 i + axis of the aggregate stream: the same operations as the test's, so ==.
TEST(GeneratorTest, AggregateWhiteNoiseScalesWithEachPositionsCount) {
  constexpr double kSigma = 0.05;
  GeneratorOptions o = Options(NoiseGeneration::kAggregate, kSigma, 0);
  for (int i = 0; i < 26; ++i) o.positions.samples.push_back(1 + 37 * i);
  const Generator g(o);
  GeneratorOptions noise_free = Options(NoiseGeneration::kAggregate, 0.0, 1);
  const Generator truth(noise_free);
  GeneratorWorkspace ws;
  const auto mu = Trial(truth, 0, 0, ws);
  const auto out = Trial(g, 11, 3, ws);
  std::vector<float> z(3 * 26);
  FastNormals(MakeRandomKey(11, 3), StreamId{0, 0, StreamTag::kWhiteAggregate}, 0, z);
  EXPECT_EQ(g.sample_counts(), o.positions.samples);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int n = o.positions.samples[i];
    EXPECT_EQ(out[i].sample_count, n);
    for (int a = 0; a < 3; ++a) {
      const double noise = kSigma / std::sqrt(static_cast<double>(n)) * z[3 * i + a];
      EXPECT_EQ(out[i].mean[a], mu[i].mean[a] + noise) << i << " " << a;
    }
  }
}

// Counts that are all N give the bits of samples_per_position = N, in both modes,
// with every process and with a random rig (both visits of a mount turning both
// ways); the time base and the window laws are then those of one N.
TEST(GeneratorTest, EqualCountsPerPositionGiveTheBitsOfOneCount) {
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    GeneratorOptions o = Options(mode, 0.1, 300);
    o.sensor = SensorKind::kGyroscope;
    o.reference = 0.5;
    o.sample_rate_hz = 819.2;
    o.transition_s = 2.0;
    o.truth.noise.bias_instability_sigma = 0.01;
    o.truth.noise.bias_instability_tau_s = 3.0;
    o.truth.noise.random_walk_per_sqrt_s = 0.001;
    o.truth.noise.turn_on_sigma = 0.02;
    o.rig = {.both_directions = true, .rate_jitter_sigma = 1e-4, .latitude_rad = 0.9};
    GeneratorOptions counted = o;
    counted.samples_per_position = 0;
    counted.positions.samples.assign(26, 300);
    const Generator one(o), each(counted);
    GeneratorWorkspace ws;
    for (std::uint64_t t = 0; t < 3; ++t) {
      EXPECT_TRUE(SameBits(Trial(one, 5, t, ws), Trial(each, 5, t, ws))) << t;
    }
  }
}

// Turning both ways, the two visits of mount k both carry its count.
TEST(GeneratorTest, BothVisitsOfAMountShareItsCount) {
  GeneratorOptions o = Options(NoiseGeneration::kRaw, 0.1, 0);
  o.sensor = SensorKind::kGyroscope;
  o.reference = 0.5;
  o.rig.both_directions = true;
  for (int k = 0; k < 26; ++k) o.positions.samples.push_back(5 + k);
  const Generator g(o);
  GeneratorWorkspace ws;
  const auto out = Trial(g, 1, 0, ws);
  ASSERT_EQ(out.size(), 52u);
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].sample_count, 5 + static_cast<int>(i / 2)) << i;
  }
}

// Raw mode's chunk buffer grows to the largest window once; with counts from 1 to
// 3 chunks per position a warm trial loop allocates nothing.
TEST(GeneratorTest, WarmTrialLoopDoesNotAllocateWithACountPerPosition) {
  for (NoiseGeneration mode : {NoiseGeneration::kAggregate, NoiseGeneration::kRaw}) {
    GeneratorOptions o = Options(mode, 0.1, 0);
    o.sample_rate_hz = 819.2;
    o.truth.noise.bias_instability_sigma = 0.01;
    o.truth.noise.bias_instability_tau_s = 30.0;
    for (int i = 0; i < 26; ++i) o.positions.samples.push_back(1 + 250 * i);
    const Generator g(o);
    GeneratorWorkspace ws;
    std::vector<StaticObservation> out(26);
    g.Generate(1, 0, out, ws);  // warms the workspace
    const long before = g_allocations.load();
    for (std::uint64_t t = 1; t < 10; ++t) g.Generate(1, t, out, ws);
    EXPECT_EQ(g_allocations.load(), before);
  }
}

TEST(GeneratorTest, BadCountsPerPositionThrowNamingTheEntry) {
  GeneratorOptions o = Options(NoiseGeneration::kAggregate, 0.1, 10);
  o.positions.samples.assign(25, 10);
  std::string message = InvalidArgumentMessage([&] { Generator g(o); });
  EXPECT_NE(message.find("GeneratorOptions.positions.samples = 25 counts"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("one per direction (26)"), std::string::npos) << message;
  o.positions.samples.assign(26, 10);
  o.positions.samples[4] = 0;
  message = InvalidArgumentMessage([&] { Generator g(o); });
  EXPECT_NE(message.find("GeneratorOptions.positions.samples[4] = 0: must be >= 1"),
            std::string::npos)
      << message;
  o.positions.samples[4] = 1;
  o.samples_per_position = 0;  // not read: every position has its count
  EXPECT_EQ(InvalidArgumentMessage([&] { Generator g(o); }), "");
}

TEST(GeneratorTest, BadOptionsThrowNamingTheField) {
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  const auto expect_rejects = [](GeneratorOptions o, const std::string& field) {
    const std::string message =
        InvalidArgumentMessage([&] { Generator g(std::move(o)); });
    EXPECT_NE(message.find("GeneratorOptions." + field), std::string::npos)
        << field << ": '" << message << "'";
  };
  GeneratorOptions o = Options(NoiseGeneration::kAggregate, 0.1, 10);
  o.positions.directions.clear();
  expect_rejects(o, "positions");
  o = Options(NoiseGeneration::kAggregate, 0.1, 10);
  o.positions.directions[3] *= 2;
  expect_rejects(o, "positions.directions[3]");
  for (double reference : {0.0, kNan, kInf}) {
    o = Options(NoiseGeneration::kAggregate, 0.1, 10);
    o.reference = reference;
    expect_rejects(o, "reference");
  }
  for (int samples : {0, -5}) {
    expect_rejects(Options(NoiseGeneration::kRaw, 0.1, samples), "samples_per_position");
  }
  for (double sigma : {-1e-9, kNan, kInf}) {
    expect_rejects(Options(NoiseGeneration::kRaw, sigma, 10), "truth.noise.white_sigma");
  }
  // A non-finite truth cannot reach the generator: CalibrationModel rejects it
  // (tests/estimators/model/calibration_model_test.cc).
  EXPECT_EQ(
      InvalidArgumentMessage([] { Generator g(Options(NoiseGeneration::kRaw, 0, 1)); }),
      "");
}

TEST(GeneratorTest, GenerateChecksItsArguments) {
  const Generator g(Options(NoiseGeneration::kAggregate, 0.1, 10));
  GeneratorWorkspace ws;
  std::vector<StaticObservation> short_out(25);
  const std::string size =
      InvalidArgumentMessage([&] { g.Generate(1, 0, short_out, ws); });
  EXPECT_NE(size.find("out has 25 elements, expected 26"), std::string::npos) << size;
  std::vector<StaticObservation> out(26);
  EXPECT_NE(InvalidArgumentMessage([&] {
              g.Generate(std::uint64_t{1} << 32, 0, out, ws);
            }).find("seed"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] {
              g.Generate(1, std::uint64_t{1} << 32, out, ws);
            }).find("trial"),
            std::string::npos);
}

}  // namespace
}  // namespace mpcal::sim::testing
