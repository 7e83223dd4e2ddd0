// SPDX-License-Identifier: BSD-3-Clause
// The raw-sample path (VariateStream, RawSampler) and its two users,
// GenerateNoiseSeries and raw-mode Generator::Generate, against references that
// draw every variate of a position in one FastNormals call and make the samples of
// an axis in one pass, as sim/generator.h and sim/noise_process.h describe them.
// The chunked code must give the same bits for any N, in particular where the
// chunks and buffers split an axis: N = 1, N = kChunk - 1, kChunk, kChunk + 1, and
// N not a multiple of the chunk.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/generator.h"
#include "sim/noise_process.h"
#include "sim/normal.h"
#include "tests/sim/test_util.h"

namespace mpcal::sim::testing {
namespace {

using estimators::StaticObservation;

constexpr std::size_t kChunk = RawSampler::kChunk;
const int kSizes[] = {1, 2, 7, 9, kChunk - 1, kChunk, kChunk + 1, 2 * kChunk + 3, 4999};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Variates [first, end) of a stream from one FastNormals call.
std::vector<float> Variates(const RandomKey& key, const StreamId& stream,
                            std::uint64_t first, std::uint64_t end) {
  std::vector<float> all(end - first + first % 4);
  FastNormals(key, stream, static_cast<std::uint32_t>(first / 4), all);
  return {all.begin() + static_cast<std::ptrdiff_t>(first % 4), all.end()};
}

// ---- VariateStream --------------------------------------------------------------

// Reads of irregular sizes, from starts inside a block, up to ranges that end
// inside a block: the concatenation is the one call's variates.
TEST(VariateStreamTest, ReadsGiveTheBitsOfOneCall) {
  const RandomKey key{12, 34};
  const StreamId stream{5, 1, StreamTag::kWhiteRaw};
  const std::size_t reads[] = {
      1, VariateStream::kMaxRead, 7, VariateStream::kMaxRead - 1, 256, 3, 1000};
  for (std::uint64_t first : {0u, 1u, 3u, 4u, 1001u}) {
    for (std::uint64_t length : {1u, 255u, 2048u, 2049u, 2305u, 9001u}) {
      const std::vector<float> expected = Variates(key, stream, first, first + length);
      VariateStream s(key, stream, first, first + length);
      std::vector<float> got;
      for (std::size_t r = 0; got.size() < length; ++r) {
        const std::size_t n = std::min<std::size_t>(reads[r % 7], length - got.size());
        const std::span<const float> read = s.Next(n);
        ASSERT_EQ(read.size(), n);
        got.insert(got.end(), read.begin(), read.end());
      }
      EXPECT_EQ(std::memcmp(got.data(), expected.data(), length * sizeof(float)), 0)
          << "first " << first << ", length " << length;
    }
  }
}

TEST(VariateStreamTest, LongReadOrReadPastTheEndIsABrokenInvariant) {
  VariateStream s(RandomKey{1, 2}, StreamId{0, 0, StreamTag::kWhiteRaw}, 2, 12);
  EXPECT_EQ(s.Next(9).size(), 9u);
  EXPECT_THROW(s.Next(2), std::logic_error);
  VariateStream wide(RandomKey{1, 2}, StreamId{0, 0, StreamTag::kWhiteRaw}, 0, 10000);
  EXPECT_THROW(wide.Next(VariateStream::kMaxRead + 1), std::logic_error);
}

// ---- The single-pass reference --------------------------------------------------

// Every variate of a position's three streams (3 N each) from one call per stream.
struct PositionVariates {
  std::vector<float> white, bias, walk;
};

PositionVariates DrawPosition(const RandomKey& key, SensorKind sensor, int position,
                              int n) {
  const auto stream = [&](StreamTag tag) {
    return Variates(key,
                    StreamId{static_cast<std::uint32_t>(position),
                             static_cast<std::uint32_t>(sensor), tag},
                    0, 3 * static_cast<std::uint64_t>(n));
  };
  return {stream(StreamTag::kWhiteRaw), stream(StreamTag::kBiasInstabilityRaw),
          stream(StreamTag::kRandomWalkRaw)};
}

// x_k of one axis in one pass (variates a N .. a N + N - 1): x_0 enters the
// position, x_k = phi x_{k-1} + sd z_k; y[k] += x_k; the last x left in `state`.
void AddProcessOnePass(const CorrelatedProcess& p, const std::vector<float>& z, int axis,
                       bool first_position, double& state, std::vector<double>& y) {
  if (!p.on) return;
  const std::size_t offset = static_cast<std::size_t>(axis) * y.size();
  double x = state;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double zk = z[offset + k];
    x = k == 0 ? EnterPosition(p, first_position, x, zk)
               : p.sample.phi * x + p.sample_sd * zk;
    y[k] += x;
  }
  state = x;
}

// y_k = sigma z_k + b_k + r_k of one axis, N samples, in one pass.
std::vector<double> NoiseOnePass(const SampleNoise& noise, const PositionVariates& v,
                                 int axis, int n, bool first_position,
                                 AxisStates& states) {
  std::vector<double> y(static_cast<std::size_t>(n));
  const std::size_t offset = static_cast<std::size_t>(axis) * y.size();
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = noise.white_sigma * static_cast<double>(v.white[offset + k]);
  }
  AddProcessOnePass(noise.bias, v.bias, axis, first_position, states.bias, y);
  AddProcessOnePass(noise.walk, v.walk, axis, first_position, states.walk, y);
  return y;
}

// Everything on, with a quantization step that is not a binary fraction.
NoiseModel Everything(double quantization_step) {
  NoiseModel noise;
  noise.white_sigma = 0.05;
  noise.bias_instability_sigma = 0.02;
  noise.bias_instability_tau_s = 2.0;
  noise.random_walk_per_sqrt_s = 0.03;
  noise.turn_on_sigma = 0.01;
  noise.quantization_step = quantization_step;
  return noise;
}

// ---- GenerateNoiseSeries ----------------------------------------------------------

TEST(RawSamplerTest, SeriesIsTheOnePassSamplesAtEveryChunkBoundary) {
  const NoiseModel noise = Everything(0.004);
  const SampleNoise sample_noise = MakeSampleNoise(noise, 100.0, 0.0, {1});
  const RandomKey key = MakeRandomKey(8, 1);
  const std::array<double, 3> c = TurnOnBias(noise, key, SensorKind::kGyroscope);
  for (int n : kSizes) {
    const PositionVariates v = DrawPosition(key, SensorKind::kGyroscope, 0, n);
    for (int axis = 0; axis < 3; ++axis) {
      NoiseSeriesOptions o;
      o.sensor = SensorKind::kGyroscope;
      o.noise = noise;
      o.sample_rate_hz = 100.0;
      o.axis = axis;
      o.true_reading = 0.3 * axis - 0.1;
      std::vector<double> series(static_cast<std::size_t>(n));
      GenerateNoiseSeries(o, 8, 1, series);
      AxisStates states;
      const std::vector<double> y = NoiseOnePass(sample_noise, v, axis, n, true, states);
      const double base = o.true_reading + c[static_cast<std::size_t>(axis)];
      for (std::size_t k = 0; k < y.size(); ++k) {
        ASSERT_TRUE(SameBits(series[k], Quantize(base + y[k], noise.quantization_step)))
            << "N " << n << ", axis " << axis << ", sample " << k;
      }
    }
  }
}

// ---- Generator::Generate, raw mode --------------------------------------------------

// The generator's summation order (sim/generator.cc) over a whole axis at once:
// element k into partial k % 8 (the last N % 8 into partial 0), then pairwise.
template <typename T>
double EightPartialSum(const std::vector<T>& x) {
  double p[8] = {};
  std::size_t i = 0;
  for (; i + 8 <= x.size(); i += 8) {
    for (std::size_t j = 0; j < 8; ++j) p[j] += x[i + j];
  }
  for (; i < x.size(); ++i) p[0] += x[i];
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}

GeneratorOptions RawOptions(const NoiseModel& noise, int n) {
  GeneratorOptions o;
  o.truth.model = estimators::CalibrationModel::FromParts(
      Eigen::Vector3d(5e-4, -3e-4, 4e-4), Eigen::Vector3d(0.02, -0.015, 0.01),
      Eigen::Vector3d(8e-4, -5e-4, 7e-4));
  o.truth.noise = noise;
  o.positions = MakePositionSet(std::vector<Eigen::Vector3d>{
      Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0.6, 0.8), Eigen::Vector3d(0, 0, -1)});
  o.reference = 9.80665;
  o.samples_per_position = n;
  o.mode = NoiseGeneration::kRaw;
  o.sample_rate_hz = 100.0;
  o.transition_s = 0.4;
  return o;
}

// Position means of trial (seed 3, trial 2) from the one-pass samples: the white
// only path sums the float variates and applies sigma once; with a process the
// samples y_k are summed (base added once), with quantization Q(base + y_k).
// Position i has N_i samples: positions.samples[i], else samples_per_position.
std::vector<Eigen::Vector3d> MeansOnePass(const GeneratorOptions& o) {
  const NoiseModel& noise = o.truth.noise;
  // Raw samples need no window law.
  const SampleNoise sample_noise =
      MakeSampleNoise(noise, o.sample_rate_hz, o.transition_s, {});
  const RandomKey key = MakeRandomKey(3, 2);
  GeneratorOptions noise_free = o;
  noise_free.truth.noise = NoiseModel{};
  const Generator truth(noise_free);
  GeneratorWorkspace ws;
  std::vector<StaticObservation> mu(o.positions.directions.size());
  truth.Generate(0, 0, mu, ws);
  const std::array<double, 3> c = TurnOnBias(noise, key, o.sensor);
  const bool white_only = !sample_noise.bias.on && !sample_noise.walk.on;
  const double q = noise.quantization_step;
  std::array<AxisStates, 3> states{};
  std::vector<Eigen::Vector3d> means;
  for (std::size_t i = 0; i < mu.size(); ++i) {
    const int n =
        o.positions.samples.empty() ? o.samples_per_position : o.positions.samples[i];
    const PositionVariates v = DrawPosition(key, o.sensor, static_cast<int>(i), n);
    Eigen::Vector3d mean;
    for (int a = 0; a < 3; ++a) {
      const double base = mu[i].mean[a] + c[static_cast<std::size_t>(a)];
      if (white_only && !(q > 0.0)) {
        const std::vector<float> z(v.white.begin() + a * n,
                                   v.white.begin() + (a + 1) * n);
        mean[a] = base + sample_noise.white_sigma * (EightPartialSum(z) / n);
        continue;
      }
      std::vector<double> y = NoiseOnePass(sample_noise, v, a, n, i == 0, states[a]);
      if (q > 0.0) {
        for (double& yk : y) yk = Quantize(base + yk, q);
        mean[a] = EightPartialSum(y) / n;
      } else {
        mean[a] = base + EightPartialSum(y) / n;
      }
    }
    means.push_back(mean);
  }
  return means;
}

TEST(RawSamplerTest, GeneratorMeansAreTheOnePassMeansAtEveryChunkBoundary) {
  NoiseModel white;
  white.white_sigma = 0.05;
  NoiseModel turn_on = white;
  turn_on.turn_on_sigma = 0.01;
  const NoiseModel cases[] = {white, turn_on, Everything(0.0), Everything(0.004)};
  for (std::size_t c = 0; c < std::size(cases); ++c) {
    for (int n : kSizes) {
      const GeneratorOptions o = RawOptions(cases[c], n);
      const Generator g(o);
      GeneratorWorkspace ws;
      std::vector<StaticObservation> out(3);
      g.Generate(3, 2, out, ws);
      const std::vector<Eigen::Vector3d> expected = MeansOnePass(o);
      for (std::size_t i = 0; i < out.size(); ++i) {
        for (int a = 0; a < 3; ++a) {
          EXPECT_TRUE(SameBits(out[i].mean[a], expected[i][a]))
              << "case " << c << ", N " << n << ", position " << i << ", axis " << a
              << ": " << out[i].mean[a] << " vs " << expected[i][a];
        }
      }
    }
  }
}

// Positions of different sample counts, each across other chunk boundaries: every
// window is drawn and summed with its own N_i, the states carried between them.
// samples_per_position = 0 is not read when the positions carry their counts.
TEST(RawSamplerTest, GeneratorMeansAreTheOnePassMeansWithACountPerPosition) {
  NoiseModel white;
  white.white_sigma = 0.05;
  const NoiseModel cases[] = {white, Everything(0.0), Everything(0.004)};
  const std::vector<int> counts[] = {{static_cast<int>(kChunk) + 1, 7, 1},
                                     {2, static_cast<int>(2 * kChunk) + 3, 4999}};
  for (std::size_t c = 0; c < std::size(cases); ++c) {
    for (const std::vector<int>& samples : counts) {
      GeneratorOptions o = RawOptions(cases[c], 0);
      o.positions.samples = samples;
      const Generator g(o);
      GeneratorWorkspace ws;
      std::vector<StaticObservation> out(3);
      g.Generate(3, 2, out, ws);
      const std::vector<Eigen::Vector3d> expected = MeansOnePass(o);
      for (std::size_t i = 0; i < out.size(); ++i) {
        EXPECT_EQ(out[i].sample_count, samples[i]);
        for (int a = 0; a < 3; ++a) {
          EXPECT_TRUE(SameBits(out[i].mean[a], expected[i][a]))
              << "case " << c << ", N " << samples[i] << ", position " << i << ", axis "
              << a << ": " << out[i].mean[a] << " vs " << expected[i][a];
        }
      }
    }
  }
}

// ---- RawSampler's own checks ------------------------------------------------------

TEST(RawSamplerTest, RejectsABadWindow) {
  const SampleNoise noise = MakeSampleNoise(Everything(0.0), 100.0, 0.0, {1});
  const RandomKey key{1, 2};
  EXPECT_EQ(InvalidArgumentMessage([&] { RawSampler s(noise, key, RawWindow{}); }), "");
  const RawWindow bad[] = {{.samples = 0},
                           {.first_axis = -1},
                           {.first_axis = 2, .last_axis = 1},
                           {.last_axis = 3}};
  for (const RawWindow& w : bad) {
    const std::string message =
        InvalidArgumentMessage([&] { RawSampler s(noise, key, w); });
    EXPECT_NE(
        message.find("RawSampler: samples " + std::to_string(w.samples) + ", axes " +
                     std::to_string(w.first_axis) + ".." + std::to_string(w.last_axis)),
        std::string::npos)
        << message;
  }
}

// A read that runs past the end of an axis would mix two axes' samples.
TEST(RawSamplerTest, ReadAcrossAnAxisIsABrokenInvariant) {
  const SampleNoise noise = MakeSampleNoise(Everything(0.0), 100.0, 0.0, {10});
  RawSampler s(noise, RandomKey{1, 2}, RawWindow{.samples = 10});
  AxisStates states;
  std::vector<double> y(6);
  s.NextNoise(y, states);
  EXPECT_THROW(s.NextNoise(y, states), std::logic_error);
  EXPECT_THROW(s.NextWhite(5), std::logic_error);
  s.NextNoise(std::span(y).first(4), states);  // the rest of axis 0
  EXPECT_EQ(s.NextWhite(10).size(), 10u);      // all of axis 1
}

}  // namespace
}  // namespace mpcal::sim::testing
