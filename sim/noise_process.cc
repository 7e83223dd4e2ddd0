// SPDX-License-Identifier: BSD-3-Clause
#include "sim/noise_process.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"

namespace mpcal::sim {
namespace {

[[noreturn]] void Reject(std::string_view name, std::string_view member, double value,
                         std::string_view constraint) {
  std::string field(name);
  if (!member.empty()) field += "." + std::string(member);
  throw std::invalid_argument(field + " = " + NumberText(value) + ": " +
                              std::string(constraint));
}

void CheckNonNegative(std::string_view name, std::string_view member, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    Reject(name, member, value, "must be finite and >= 0");
  }
}

// ---- Window law by composition of blocks ---------------------------------------
//
// A block of m steps entered with state x (the sample before the block):
//   x_m = f x + eta,   S = sum_{k=1}^{m} x_k = g x + zeta,
//   Cov(zeta, eta) = [[P, R], [R, Q]].
// One step: f = g = phi, P = R = Q = v. Block A then block B (B entered with A's
// last state x_A = f_A x + eta_A):
//   f = f_A f_B,  g = g_A + f_A g_B,
//   zeta = zeta_A + g_B eta_A + zeta_B,   eta = f_B eta_A + eta_B, hence
//   P = P_A + 2 g_B R_A + g_B^2 Q_A + P_B
//   R = f_B (R_A + g_B Q_A) + R_B
//   Q = f_B^2 Q_A + Q_B
// Every term is >= 0 (phi >= 0), so no cancellation. The law of a block depends only
// on its length, so the order in which blocks of a binary expansion are composed
// does not matter.
struct Block {
  double f = 1.0, g = 0.0, P = 0.0, R = 0.0, Q = 0.0;  // the empty block
};

Block Compose(const Block& a, const Block& b) {
  return Block{a.f * b.f, a.g + a.f * b.g, a.P + 2.0 * b.g * a.R + b.g * b.g * a.Q + b.P,
               b.f * (a.R + b.g * a.Q) + b.R, b.f * b.f * a.Q + b.Q};
}

Block Steps(const LinearStep& step, std::uint64_t n) {
  Block result;
  Block power{step.phi, step.phi, step.variance, step.variance, step.variance};
  while (n > 0) {
    if ((n & 1u) != 0) result = Compose(result, power);
    n >>= 1;
    if (n > 0) power = Compose(power, power);
  }
  return result;
}

}  // namespace

double WhiteSigmaPerSample(const NoiseModel& noise, double sample_rate_hz) {
  if (noise.white_density_per_sqrt_hz > 0.0) {
    return noise.white_density_per_sqrt_hz * std::sqrt(sample_rate_hz);  // (W)
  }
  return noise.white_sigma;
}

void ValidateNoiseModel(const NoiseModel& noise, double sample_rate_hz, bool raw,
                        std::string_view noise_name, std::string_view rate_name) {
  CheckNonNegative(noise_name, "white_sigma", noise.white_sigma);
  CheckNonNegative(noise_name, "white_density_per_sqrt_hz",
                   noise.white_density_per_sqrt_hz);
  CheckNonNegative(noise_name, "bias_instability_sigma", noise.bias_instability_sigma);
  CheckNonNegative(noise_name, "bias_instability_tau_s", noise.bias_instability_tau_s);
  CheckNonNegative(noise_name, "random_walk_per_sqrt_s", noise.random_walk_per_sqrt_s);
  CheckNonNegative(noise_name, "quantization_step", noise.quantization_step);
  CheckNonNegative(noise_name, "turn_on_sigma", noise.turn_on_sigma);
  if (noise.white_sigma > 0.0 && noise.white_density_per_sqrt_hz > 0.0) {
    Reject(noise_name, "white_density_per_sqrt_hz", noise.white_density_per_sqrt_hz,
           "give white_sigma or white_density_per_sqrt_hz, not both (white_sigma = " +
               NumberText(noise.white_sigma) + ")");
  }
  if (noise.bias_instability_sigma > 0.0 && noise.bias_instability_tau_s <= 0.0) {
    Reject(noise_name, "bias_instability_tau_s", noise.bias_instability_tau_s,
           "must be > 0 when bias_instability_sigma > 0");
  }
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz < 0.0) {
    Reject(rate_name, "", sample_rate_hz, "must be finite and >= 0");
  }
  const bool needs_rate = noise.white_density_per_sqrt_hz > 0.0 ||
                          noise.bias_instability_sigma > 0.0 ||
                          noise.random_walk_per_sqrt_s > 0.0;
  if (needs_rate && sample_rate_hz <= 0.0) {
    Reject(rate_name, "", sample_rate_hz,
           "must be > 0 with a white noise density, a bias instability or a random "
           "walk");
  }
  if (noise.quantization_step > 0.0 && !raw) {
    Reject(noise_name, "quantization_step", noise.quantization_step,
           "quantization needs noise_generation: raw (aggregate mode draws the "
           "position means, never the samples to quantize)");
  }
}

LinearStep GaussMarkovStep(double sigma, double tau_s, double duration_s) {
  const double a = duration_s / tau_s;
  return LinearStep{std::exp(-a), sigma * sigma * -std::expm1(-2.0 * a)};  // (GM)
}

LinearStep RandomWalkStep(double k_per_sqrt_s, double duration_s) {
  return LinearStep{1.0, k_per_sqrt_s * k_per_sqrt_s * duration_s};  // (RW)
}

WindowLaw MakeWindowLaw(const LinearStep& step, int samples) {
  if (samples < 1) {
    throw std::invalid_argument("MakeWindowLaw: samples = " + std::to_string(samples) +
                                ": must be >= 1");
  }
  if (!(step.phi >= 0.0 && step.phi <= 1.0) || !std::isfinite(step.variance) ||
      step.variance < 0.0) {
    throw std::invalid_argument("MakeWindowLaw: step (phi " + NumberText(step.phi) +
                                ", variance " + NumberText(step.variance) +
                                "): needs 0 <= phi <= 1 and a finite variance >= 0");
  }
  const double n_samples = samples;
  const Block b = Steps(step, static_cast<std::uint64_t>(samples - 1));
  WindowLaw w;
  w.mean_gain = (1.0 + b.g) / n_samples;  // M = (x_0 + S) / N
  w.last_gain = b.f;
  w.var_mean = b.P / (n_samples * n_samples);
  w.cov = b.R / n_samples;
  w.var_last = b.Q;
  w.l11 = std::sqrt(w.var_mean);
  w.l21 = w.l11 > 0.0 ? w.cov / w.l11 : 0.0;
  w.l22 = std::sqrt(std::max(0.0, w.var_last - w.l21 * w.l21));
  return w;
}

namespace {

CorrelatedProcess MakeProcess(double initial_sd, const LinearStep& sample,
                              const LinearStep& gap,
                              const std::vector<int>& window_samples) {
  CorrelatedProcess p;
  p.on = true;
  p.initial_sd = initial_sd;
  p.sample = sample;
  p.gap = gap;
  p.sample_sd = std::sqrt(sample.variance);
  p.gap_sd = std::sqrt(gap.variance);
  for (const int n : window_samples) p.windows.push_back(MakeWindowLaw(sample, n));
  return p;
}

}  // namespace

CorrelatedProcess MakeBiasInstability(const NoiseModel& noise, double sample_rate_hz,
                                      double transition_s,
                                      const std::vector<int>& window_samples) {
  const double sigma = noise.bias_instability_sigma;
  if (!(sigma > 0.0)) return {};
  const double tau = noise.bias_instability_tau_s;
  const double dt = 1.0 / sample_rate_hz;
  return MakeProcess(sigma, GaussMarkovStep(sigma, tau, dt),
                     GaussMarkovStep(sigma, tau, dt + transition_s), window_samples);
}

CorrelatedProcess MakeRandomWalk(const NoiseModel& noise, double sample_rate_hz,
                                 double transition_s,
                                 const std::vector<int>& window_samples) {
  const double k = noise.random_walk_per_sqrt_s;
  if (!(k > 0.0)) return {};
  const double dt = 1.0 / sample_rate_hz;
  return MakeProcess(0.0, RandomWalkStep(k, dt), RandomWalkStep(k, dt + transition_s),
                     window_samples);
}

SampleNoise MakeSampleNoise(const NoiseModel& noise, double sample_rate_hz,
                            double transition_s, const std::vector<int>& window_samples) {
  return SampleNoise{
      WhiteSigmaPerSample(noise, sample_rate_hz),
      MakeBiasInstability(noise, sample_rate_hz, transition_s, window_samples),
      MakeRandomWalk(noise, sample_rate_hz, transition_s, window_samples),
      noise.quantization_step};
}

std::array<double, 3> TurnOnBias(const NoiseModel& noise, const RandomKey& key,
                                 SensorKind sensor) {
  const double sigma = noise.turn_on_sigma;
  if (!(sigma > 0.0)) return {0.0, 0.0, 0.0};
  double z[3];
  PreciseNormals(
      key, StreamId{0, static_cast<std::uint32_t>(sensor), StreamTag::kTurnOnBias}, 0, z);
  return {sigma * z[0], sigma * z[1], sigma * z[2]};
}

// ---- VariateStream ------------------------------------------------------------------

VariateStream::VariateStream(const RandomKey& key, const StreamId& stream,
                             std::uint64_t first, std::uint64_t end)
    : key_(key),
      stream_(stream),
      next_draw_(first - first % 4),
      end_(end),
      skip_(static_cast<std::size_t>(first % 4)) {}

void VariateStream::RejectRead(std::size_t n) {
  throw std::logic_error("VariateStream: a read of " + std::to_string(n) +
                         " variates, more than " + std::to_string(kMaxRead));
}

// Keeps the unread variates (fewer than n <= kMaxRead) at the front and draws
// whole groups behind them, as many as fit (at least kMaxRead + 1 - left
// variates), or the rest of the range.
void VariateStream::Refill(std::size_t n) {
  const std::size_t left = size_ - begin_;
  if (begin_ > 0) {
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(begin_),
              buffer_.begin() + static_cast<std::ptrdiff_t>(size_), buffer_.begin());
  }
  const std::size_t room =
      (buffer_.size() - left) / kFastNormalsGroup * kFastNormalsGroup;
  const auto count =
      static_cast<std::size_t>(std::min<std::uint64_t>(room, end_ - next_draw_));
  FastNormals(key_, stream_, static_cast<std::uint32_t>(next_draw_ / 4),
              std::span<float>(buffer_.data() + left, count));
  next_draw_ += count;
  begin_ = skip_;  // only the first draw starts before `first`
  skip_ = 0;
  size_ = left + count;
  if (size_ - begin_ < n) {
    throw std::logic_error("VariateStream: a read of " + std::to_string(n) +
                           " variates runs past the end of the range");
  }
}

// ---- RawSampler ---------------------------------------------------------------------

namespace {

// w.samples, once checked.
std::size_t CheckedSamples(const RawWindow& w) {
  if (w.samples < 1 || w.first_axis < 0 || w.first_axis > w.last_axis ||
      w.last_axis > 2) {
    throw std::invalid_argument("RawSampler: samples " + std::to_string(w.samples) +
                                ", axes " + std::to_string(w.first_axis) + ".." +
                                std::to_string(w.last_axis) +
                                ": needs samples >= 1 and 0 <= first <= last <= 2");
  }
  return static_cast<std::size_t>(w.samples);
}

VariateStream Stream(const RandomKey& key, const RawWindow& w, StreamTag tag) {
  const auto n = static_cast<std::uint64_t>(w.samples);
  return VariateStream(key,
                       StreamId{static_cast<std::uint32_t>(w.position),
                                static_cast<std::uint32_t>(w.sensor), tag},
                       static_cast<std::uint64_t>(w.first_axis) * n,
                       static_cast<std::uint64_t>(w.last_axis + 1) * n);
}

// y[k] += x_k over a read, x_k = phi x_{k-1} + sd z[k] from x (the state at the
// sample before the read); a read that starts the axis enters the position
// instead, x_0 = EnterPosition(p, first_position, x, z[0]) (x is then the state
// at the previous position's last sample). Returns the state at the read's last
// sample.
double AddProcess(const CorrelatedProcess& p, bool starts_axis, bool first_position,
                  double x, std::span<const float> z, std::span<double> y) {
  std::size_t k = 0;
  if (starts_axis) {
    x = EnterPosition(p, first_position, x, z[0]);
    y[0] += x;
    k = 1;
  }
  const double phi = p.sample.phi;
  const double sd = p.sample_sd;
  for (; k < z.size(); ++k) {
    x = phi * x + sd * static_cast<double>(z[k]);  // (GM), (RW)
    y[k] += x;
  }
  return x;
}

}  // namespace

RawSampler::RawSampler(const SampleNoise& noise, const RandomKey& key,
                       const RawWindow& window)
    : noise_(noise),
      first_position_(window.position == 0),
      samples_(CheckedSamples(window)),
      white_(Stream(key, window, StreamTag::kWhiteRaw)),
      bias_(Stream(key, window, StreamTag::kBiasInstabilityRaw)),
      walk_(Stream(key, window, StreamTag::kRandomWalkRaw)) {}

void RawSampler::RejectRead(std::size_t n) const {
  throw std::logic_error("RawSampler: a read of " + std::to_string(n) + " at sample " +
                         std::to_string(sample_) + " runs past the axis' " +
                         std::to_string(samples_));
}

void RawSampler::NextNoise(std::span<double> y, AxisStates& states) {
  if (y.empty()) return;
  const bool starts_axis = Advance(y.size());
  const std::span<const float> z = white_.Next(y.size());
  const double sigma = noise_.white_sigma;
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = sigma * static_cast<double>(z[k]);  // (W)
  }
  if (noise_.bias.on) {
    states.bias = AddProcess(noise_.bias, starts_axis, first_position_, states.bias,
                             bias_.Next(y.size()), y);
  }
  if (noise_.walk.on) {
    states.walk = AddProcess(noise_.walk, starts_axis, first_position_, states.walk,
                             walk_.Next(y.size()), y);
  }
}

void RawSampler::NextReadings(std::span<double> y, double base, AxisStates& states) {
  NextNoise(y, states);
  const double q = noise_.quantization_step;      // a local: y cannot alias it
  for (double& v : y) v = Quantize(base + v, q);  // (Q)
}

namespace {

void ValidateSeries(const NoiseSeriesOptions& options, std::size_t length) {
  ValidateNoiseModel(options.noise, options.sample_rate_hz, true,
                     "NoiseSeriesOptions.noise", "NoiseSeriesOptions.sample_rate_hz");
  if (!(options.sample_rate_hz > 0.0)) {
    Reject("NoiseSeriesOptions.sample_rate_hz", "", options.sample_rate_hz,
           "must be > 0");
  }
  if (options.axis < 0 || options.axis > 2) {
    Reject("NoiseSeriesOptions.axis", "", options.axis, "must be 0, 1 or 2");
  }
  if (!std::isfinite(options.true_reading)) {
    Reject("NoiseSeriesOptions.true_reading", "", options.true_reading, "must be finite");
  }
  constexpr std::size_t kMaxLength = std::numeric_limits<int>::max();
  if (length == 0 || length > kMaxLength) {
    throw std::invalid_argument("GenerateNoiseSeries: out has " + std::to_string(length) +
                                " elements: must be 1 .. 2147483647");
  }
}

}  // namespace

void GenerateNoiseSeries(const NoiseSeriesOptions& options, std::uint64_t seed,
                         std::uint64_t trial, std::span<double> out) {
  ValidateSeries(options, out.size());
  const RandomKey key = MakeRandomKey(seed, trial);
  const int length = static_cast<int>(out.size());
  // The generator's noise of one window; the gap is unused and no window law needed.
  const SampleNoise noise =
      MakeSampleNoise(options.noise, options.sample_rate_hz, 0.0, {});
  const double base =
      options.true_reading + TurnOnBias(options.noise, key, options.sensor)[options.axis];
  RawSampler sampler(noise, key,
                     RawWindow{options.sensor, 0, length, options.axis, options.axis});
  AxisStates states;
  for (std::size_t begin = 0; begin < out.size(); begin += RawSampler::kChunk) {
    const std::size_t n = std::min(RawSampler::kChunk, out.size() - begin);
    sampler.NextReadings(out.subspan(begin, n), base, states);
  }
}

}  // namespace mpcal::sim
