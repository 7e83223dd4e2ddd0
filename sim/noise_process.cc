#include "sim/noise_process.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

namespace mpcal::sim {
namespace {

// The shortest text that reads back as x ("0.05", "1e-09").
std::string Text(double x) {
  std::array<char, 32> buffer{};
  const auto [end, error] =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), x);
  return error == std::errc() ? std::string(buffer.data(), end) : std::to_string(x);
}

[[noreturn]] void Reject(std::string_view name, std::string_view member, double value,
                         std::string_view constraint) {
  std::string field(name);
  if (!member.empty()) field += "." + std::string(member);
  throw std::invalid_argument(field + " = " + Text(value) + ": " +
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

// ---- Raw series -------------------------------------------------------------------

constexpr std::size_t kChunk = 2048;  // samples per chunk of GenerateNoiseSeries

// Variates [first, first + out.size()) of a stream; scratch holds out.size() + 3.
void FastNormalsFrom(const RandomKey& key, const StreamId& stream, std::uint64_t first,
                     std::span<float> out, std::span<float> scratch) {
  const std::size_t skip = static_cast<std::size_t>(first % 4);
  const std::span<float> drawn = scratch.first(skip + out.size());
  FastNormals(key, stream, static_cast<std::uint32_t>(first / 4), drawn);
  std::copy(drawn.begin() + static_cast<std::ptrdiff_t>(skip), drawn.end(), out.begin());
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
               Text(noise.white_sigma) + ")");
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
    throw std::invalid_argument("MakeWindowLaw: step (phi " + Text(step.phi) +
                                ", variance " + Text(step.variance) +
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
                              const LinearStep& gap, int samples) {
  CorrelatedProcess p;
  p.on = true;
  p.initial_sd = initial_sd;
  p.sample = sample;
  p.gap = gap;
  p.sample_sd = std::sqrt(sample.variance);
  p.gap_sd = std::sqrt(gap.variance);
  p.window = MakeWindowLaw(sample, samples);
  return p;
}

}  // namespace

CorrelatedProcess MakeBiasInstability(const NoiseModel& noise, double sample_rate_hz,
                                      double transition_s, int samples) {
  const double sigma = noise.bias_instability_sigma;
  if (!(sigma > 0.0)) return {};
  const double tau = noise.bias_instability_tau_s;
  const double dt = 1.0 / sample_rate_hz;
  return MakeProcess(sigma, GaussMarkovStep(sigma, tau, dt),
                     GaussMarkovStep(sigma, tau, dt + transition_s), samples);
}

CorrelatedProcess MakeRandomWalk(const NoiseModel& noise, double sample_rate_hz,
                                 double transition_s, int samples) {
  const double k = noise.random_walk_per_sqrt_s;
  if (!(k > 0.0)) return {};
  const double dt = 1.0 / sample_rate_hz;
  return MakeProcess(0.0, RandomWalkStep(k, dt), RandomWalkStep(k, dt + transition_s),
                     samples);
}

double ContinuePath(const CorrelatedProcess& p, double x_before, std::span<const float> z,
                    std::span<double> out) {
  const double phi = p.sample.phi;
  const double sd = p.sample_sd;
  double x = x_before;
  for (std::size_t k = 0; k < z.size(); ++k) {
    x = phi * x + sd * static_cast<double>(z[k]);  // (GM), (RW)
    out[k] += x;
  }
  return x;
}

double AddPath(const CorrelatedProcess& p, double x0, std::span<const float> z,
               std::span<double> out) {
  if (z.empty()) return x0;
  out[0] += x0;
  return ContinuePath(p, x0, z.subspan(1), out.subspan(1, z.size() - 1));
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
  const NoiseModel& noise = options.noise;
  const RandomKey key = MakeRandomKey(seed, trial);
  const auto sensor = static_cast<std::uint32_t>(options.sensor);
  const int length = static_cast<int>(out.size());
  const double fs = options.sample_rate_hz;
  // The processes as the generator builds them; the gap and window are unused.
  const CorrelatedProcess bias = MakeBiasInstability(noise, fs, 0.0, 1);
  const CorrelatedProcess walk = MakeRandomWalk(noise, fs, 0.0, 1);
  const double white = WhiteSigmaPerSample(noise, fs);
  double turn_on[3] = {0.0, 0.0, 0.0};
  if (noise.turn_on_sigma > 0.0) {
    PreciseNormals(key, StreamId{0, sensor, StreamTag::kTurnOnBias}, 0, turn_on);
  }
  const double base = options.true_reading + noise.turn_on_sigma * turn_on[options.axis];

  std::array<float, kChunk + 3> scratch;
  std::array<float, kChunk> z;
  const std::uint64_t first =
      static_cast<std::uint64_t>(options.axis) * static_cast<std::uint64_t>(length);
  double x_bias = 0.0, x_walk = 0.0;
  for (std::size_t begin = 0; begin < out.size(); begin += kChunk) {
    const std::size_t n = std::min(kChunk, out.size() - begin);
    const std::span<double> y = out.subspan(begin, n);
    const std::span<float> zn(z.data(), n);
    FastNormalsFrom(key, StreamId{0, sensor, StreamTag::kWhiteRaw}, first + begin, zn,
                    scratch);
    for (std::size_t k = 0; k < n; ++k) y[k] = white * static_cast<double>(zn[k]);  // (W)
    for (auto [process, tag, state] :
         {std::tuple{&bias, StreamTag::kBiasInstabilityRaw, &x_bias},
          std::tuple{&walk, StreamTag::kRandomWalkRaw, &x_walk}}) {
      if (!process->on) continue;
      FastNormalsFrom(key, StreamId{0, sensor, tag}, first + begin, zn, scratch);
      *state = begin == 0
                   ? AddPath(*process, EnterPosition(*process, true, 0.0, zn[0]), zn, y)
                   : ContinuePath(*process, *state, zn, y);
    }
    for (double& v : y) v = Quantize(base + v, noise.quantization_step);
  }
}

}  // namespace mpcal::sim
