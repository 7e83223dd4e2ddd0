// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The noise processes of NoiseModel (sim/sensor_truth.h) in discrete time, and the
// exact law of what aggregate mode draws instead of the samples.
//
// Time base. Samples come at fs = sample_rate_hz, dt = 1/fs. The positions of a
// trial are visited in order, N_i samples at position i (samples_per_position, or
// each position's own count: PositionSet::samples); between the last sample of one
// position and the first of the next there are transition_s seconds with no
// samples, so that step lasts h = dt + transition_s. The processes run through the
// whole trial: drift correlates the positions.
//
// Discretisation (exact for the continuous processes sampled at these times):
//
//   white            e_k = sigma_d z_k,  sigma_d = white_sigma or N sqrt(fs)    (W)
//   Gauss-Markov     b_{k+1} = phi b_k + w_k,  phi = exp(-dt/tau),                (GM)
//                    Var w_k = sigma_b^2 (1 - phi^2),  b_0 ~ N(0, sigma_b^2)
//   random walk      r_{k+1} = r_k + K sqrt(dt) z_k,  r_0 = 0                    (RW)
//   across a gap     the same with dt -> h: phi_h = exp(-h/tau),
//                    Var = sigma_b^2 (1 - phi_h^2) (GM);  Var = K^2 h (RW)
//   turn-on          c ~ N(0, sigma_on^2), constant through the trial
//   quantization     Q(x) = q round(x / q)                                        (Q)
//
// [IEEE952] Annex C (the Allan signatures), [Gelb1974] (Gauss-Markov).
// Both GM and RW are the scalar linear-Gaussian recursion x_{k+1} = phi x_k +
// sqrt(v) z_k (RW: phi = 1), a LinearStep below.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "sim/normal.h"
#include "sim/sensor_truth.h"

namespace mpcal::sim {

// Per-sample sigma of the white noise: white_sigma, or white_density * sqrt(fs)
// (W). 0 if neither is set. sample_rate_hz is only read for the density.
double WhiteSigmaPerSample(const NoiseModel& noise, double sample_rate_hz);

// Throws std::invalid_argument "<noise_name>.<member> = <value>: <constraint>" (or
// "<rate_name> = ...") unless every member is finite and >= 0, at most one of
// white_sigma and white_density_per_sqrt_hz is > 0, bias_instability_sigma > 0
// comes with bias_instability_tau_s > 0, sample_rate_hz is finite and > 0 when the
// density, the bias instability or the random walk is on (else finite and >= 0:
// 0 = not given), and quantization_step > 0 only with raw = true ("quantization
// needs noise_generation: raw").
void ValidateNoiseModel(const NoiseModel& noise, double sample_rate_hz, bool raw,
                        std::string_view noise_name, std::string_view rate_name);

// One step of x_{k+1} = phi x_k + sqrt(variance) z_k, z_k ~ N(0, 1).
struct LinearStep {
  double phi = 1.0;
  double variance = 0.0;
};
// (GM) over `duration_s`: phi = exp(-d/tau), variance = sigma^2 (1 - phi^2)
// (computed as -expm1(-2 d/tau), exact for d << tau).
LinearStep GaussMarkovStep(double sigma, double tau_s, double duration_s);
// (RW) over `duration_s`: phi = 1, variance = K^2 d.
LinearStep RandomWalkStep(double k_per_sqrt_s, double duration_s);

// Joint law of a window of N samples x_0 .. x_{N-1} of a LinearStep recursion,
// given the state x_0 at its first sample: the window mean M = (1/N) sum x_k and
// the state L = x_{N-1} at its last sample are jointly Gaussian,
//
//   [M]   [mean_gain]        [var_mean  cov     ]
//   [L] ~ [last_gain] x_0,   [cov       var_last]
//
// Derivation, n = N - 1 steps with innovations w_j (Var w_j = v), j = 1..n:
//   x_k = phi^k x_0 + sum_{j=1}^{k} phi^(k-j) w_j
//   M   = [(1/N) sum_{k=0}^{n} phi^k] x_0 + (1/N) sum_j c_j w_j,
//         c_j = sum_{k=j}^{n} phi^(k-j) = (1 - phi^i) / (1 - phi),  i = N - j
//   L   = phi^n x_0 + sum_j phi^(n-j) w_j = phi^n x_0 + sum_i phi^(i-1) w_(N-i)
// so, summing over i = 1..n (geometric series; RW is the limit phi -> 1):
//
//   GM (phi < 1)                                   RW (phi = 1)
//   mean_gain = (1 - phi^N) / (N (1 - phi))        1
//   last_gain = phi^n                              1
//   var_last  = v sum phi^(2(i-1))                 v n
//             = sigma_b^2 (1 - phi^(2n))
//   cov       = (v/N) sum (1-phi^i) phi^(i-1)/(1-phi)   v n (n+1) / (2N)
//             = sigma_b^2 (1 - phi^n)(1 - phi^N) / (N (1 - phi))
//   var_mean  = (v/N^2) sum (1-phi^i)^2/(1-phi)^2       v n (n+1)(2n+1) / (6N^2)
//             = v/(N^2 (1-phi)^2) [n - 2 phi (1-phi^n)/(1-phi)
//                                    + phi^2 (1-phi^(2n))/(1-phi^2)]
//
// (GM uses v = sigma_b^2 (1 - phi^2) = sigma_b^2 (1-phi)(1+phi), and
// sum_{i=1}^{n} (1-phi^i) phi^(i-1) = (1-phi^n)(1-phi^N) / (1-phi^2).)
// The bracket of var_mean cancels catastrophically when N dt << tau (its terms are
// ~n, their sum ~(n dt/tau)^2 n/3), so the code does not evaluate it: it builds
// the window from one-step blocks with the exact composition rule of two
// consecutive blocks (WindowLaw's .cc), by binary powering in O(log N) — every
// term a sum of non-negative numbers, so the result is accurate to a few ulps per
// level for any phi in [0, 1]; the tests check it against the closed forms above.
// Cholesky factor of the covariance, for sampling with z1, z2 ~ N(0, 1):
//   M = mean_gain x_0 + l11 z1,   L = last_gain x_0 + l21 z1 + l22 z2
//   l11 = sqrt(var_mean), l21 = cov / l11 (0 if l11 = 0),
//   l22 = sqrt(max(0, var_last - l21^2))   (N = 2 is exactly singular: l22 = 0)
struct WindowLaw {
  double mean_gain = 1.0;
  double last_gain = 1.0;
  double var_mean = 0.0;
  double cov = 0.0;
  double var_last = 0.0;
  double l11 = 0.0, l21 = 0.0, l22 = 0.0;
};
// Throws std::invalid_argument unless samples >= 1, 0 <= step.phi <= 1 and
// step.variance >= 0 (all finite). (phi underflows to 0 for tau << dt: the GM
// samples are then independent.)
WindowLaw MakeWindowLaw(const LinearStep& step, int samples);

// One time-correlated process (GM or RW) of one axis, as a generator runs it.
struct CorrelatedProcess {
  bool on = false;
  double initial_sd = 0.0;  // of x_0 at the first sample of the trial: sigma_b | 0
  LinearStep sample;        // one sample period dt
  LinearStep gap;           // last sample of a position -> first of the next (h)
  double sample_sd = 0.0;   // sqrt(sample.variance)
  double gap_sd = 0.0;      // sqrt(gap.variance)
  // windows[j]: the law of a window of window_samples[j] samples (the distinct
  // counts of a trial's positions; one law when they all have N).
  std::vector<WindowLaw> windows;
};
// From a NoiseModel that ValidateNoiseModel accepts; `on` is false (and nothing
// else is set) when the process is off. Each of window_samples >= 1 (none: no
// window laws, for raw samples only), transition_s >= 0.
CorrelatedProcess MakeBiasInstability(const NoiseModel& noise, double sample_rate_hz,
                                      double transition_s,
                                      const std::vector<int>& window_samples);
CorrelatedProcess MakeRandomWalk(const NoiseModel& noise, double sample_rate_hz,
                                 double transition_s,
                                 const std::vector<int>& window_samples);

// The state x_0 at the first sample of a position: initial_sd z (first position)
// or gap.phi x_last + gap_sd z (later ones).
inline double EnterPosition(const CorrelatedProcess& p, bool first_position,
                            double x_last, double z) {
  return first_position ? p.initial_sd * z : p.gap.phi * x_last + p.gap_sd * z;
}

// (Q): q round(x / q); std::round (ties, probability 0 for a continuous input,
// away from zero) is exact, symmetric about 0 and independent of the
// floating-point rounding mode. q = 0 returns x.
inline double Quantize(double x, double q);

// The turn-on bias c of each axis: turn_on_sigma times PreciseNormals variates
// 0, 1, 2 of stream (0, sensor, kTurnOnBias); zeros, and nothing drawn, when
// turn_on_sigma is 0. The same in both modes and in GenerateNoiseSeries.
std::array<double, 3> TurnOnBias(const NoiseModel& noise, const RandomKey& key,
                                 SensorKind sensor);

// ---- Raw mode: every sample of an axis at a position, chunk by chunk ------------

// What every raw sample is made of (the same for the three axes):
//   y_k = Q(mu + c + sigma z_k + b_k + r_k)         (W), (GM), (RW), (Q)
// with mu + c the noise-free reading and the turn-on bias (given by the caller).
struct SampleNoise {
  double white_sigma = 0.0;        // sigma: WhiteSigmaPerSample
  CorrelatedProcess bias;          // b_k: MakeBiasInstability (on or off)
  CorrelatedProcess walk;          // r_k: MakeRandomWalk (on or off)
  double quantization_step = 0.0;  // q; 0 = none
};
// From a NoiseModel that ValidateNoiseModel accepts; window_samples the counts
// N >= 1 of the window laws (CorrelatedProcess::windows), transition_s >= 0.
SampleNoise MakeSampleNoise(const NoiseModel& noise, double sample_rate_hz,
                            double transition_s, const std::vector<int>& window_samples);

// Consecutive FastNormals variates [first, end) of one stream, handed out in reads
// of up to kMaxRead from a buffer of kMaxRead + kFastNormalsGroup floats (9 KB).
// The bits are those of one FastNormals call over the range; every draw but the
// last is a whole number of groups, so the cost is that of one call too (a read
// that starts inside a block adds up to 3 variates). Nothing is drawn before the
// first read, so a stream that is never read costs nothing.
class VariateStream {
 public:
  static constexpr std::size_t kMaxRead = 2048;
  VariateStream(const RandomKey& key, const StreamId& stream, std::uint64_t first,
                std::uint64_t end);
  // The next n variates, n <= kMaxRead; valid until the next call. Throws
  // std::logic_error for a longer read or one past `end` (broken invariants of
  // the caller).
  std::span<const float> Next(std::size_t n);

 private:
  void Refill(std::size_t n);
  [[noreturn]] static void RejectRead(std::size_t n);

  RandomKey key_;
  StreamId stream_;
  std::uint64_t next_draw_;  // the first variate not drawn yet (a multiple of 4)
  std::uint64_t end_;
  std::size_t skip_;  // first % 4: variates of the first block before `first`
  std::size_t begin_ = 0, size_ = 0;  // unread variates: buffer_[begin_, size_)
  alignas(64) std::array<float, kMaxRead + kFastNormalsGroup> buffer_;
};

// The states of one axis' processes, b and r at the last sample made so far,
// carried through a trial from position to position (unused when a process is off).
struct AxisStates {
  double bias = 0.0;
  double walk = 0.0;
};

// Which samples a RawSampler makes: axes first_axis .. last_axis, in that order, of
// a position of N = samples samples per axis.
struct RawWindow {
  SensorKind sensor = SensorKind::kAccelerometer;
  int position = 0;  // the stream's position word; 0 is the trial's first
  int samples = 1;   // N >= 1
  int first_axis = 0;
  int last_axis = 2;
};

// The one implementation of raw mode's samples, for Generator::Generate and
// GenerateNoiseSeries (sim/generator.h gives the streams and their variate
// numbers: sample k of `axis` is variate axis * N + k of the white, GM and RW
// streams of the position). Per axis, in reads of at most kChunk samples (a
// multiple of 8), each read continuing where the last ended:
//
//   y_k = sigma z_k + b_k + r_k                                (W), (GM), (RW)
//   b_k = phi b_{k-1} + sample_sd w_k  for k >= 1, w the GM stream's variates
//   b_0 = EnterPosition(bias, position == 0, states.bias, w_0)
//   (r_k the same with the RW stream), states.bias = b_{N-1} after the axis;
//
// NextReadings returns Q(base + y_k) instead (base = mu + c). The sampler owns
// its three VariateStreams (27 KB: put it on the stack); the states live with the
// caller, who carries them to the next position.
class RawSampler {
 public:
  static constexpr std::size_t kChunk = VariateStream::kMaxRead;
  // Throws std::invalid_argument unless 1 <= samples and 0 <= first_axis <=
  // last_axis <= 2.
  RawSampler(const SampleNoise& noise, const RandomKey& key, const RawWindow& window);

  // The next y.size() samples of the axis under way: y_k above, or Q(base + y_k).
  // The reads of an axis add up to N, each of at most kChunk; a longer read, or
  // one past the axis' end, throws std::logic_error (a broken invariant).
  void NextNoise(std::span<double> y, AxisStates& states);
  void NextReadings(std::span<double> y, double base, AxisStates& states);
  // The next n white variates z_k of the axis under way (n <= kChunk): for the
  // generator's white-only mean sigma (1/N) sum z_k, which sums the floats first.
  std::span<const float> NextWhite(std::size_t n);

 private:
  // Moves past a read of n samples; true if the read starts an axis. Throws
  // std::logic_error if it runs past the axis' end.
  bool Advance(std::size_t n);
  [[noreturn]] void RejectRead(std::size_t n) const;

  const SampleNoise& noise_;
  bool first_position_;
  std::size_t samples_;
  std::size_t sample_ = 0;  // index within the axis of the next sample
  VariateStream white_, bias_, walk_;
};

// ---- One long raw stream of one axis: the input of an Allan analysis -------------

struct NoiseSeriesOptions {
  SensorKind sensor = SensorKind::kAccelerometer;
  NoiseModel noise;
  double sample_rate_hz = 0.0;  // fs > 0
  int axis = 0;                 // 0, 1 or 2
  double true_reading = 0.0;    // mu: the noise-free reading [u] (matters for Q)
};

// out[k] = Q(mu + c + e_k + b_k + r_k), k = 0 .. out.size(): the samples of `axis`
// that raw-mode Generator::Generate (sim/generator.h) draws for (seed, trial) at
// the first position of a trial with samples_per_position = out.size() — the same
// RawSampler on the same variates (streams of position 0; the white and the
// processes' variate of sample k of `axis` is number axis * out.size() + k), so the
// mean of the series equals that position's mean up to the order of the sum. A
// series of another length is another realisation, not a prefix. Memory: out, and
// the RawSampler on the stack. Throws std::invalid_argument for a NoiseModel that
// ValidateNoiseModel(noise, fs, raw = true) rejects, fs <= 0, axis not in 0..2, out empty
// or longer than 2^31 - 1, or a seed or trial that does not fit in 32 bits.
void GenerateNoiseSeries(const NoiseSeriesOptions& options, std::uint64_t seed,
                         std::uint64_t trial, std::span<double> out);

// ---- inline definitions ----------------------------------------------------------

inline double Quantize(double x, double q) {
  return q > 0.0 ? q * std::round(x / q) : x;  // (Q)
}

// Inline: the white-only raw path reads a few variates per position at small N.
inline std::span<const float> VariateStream::Next(std::size_t n) {
  if (n > kMaxRead) RejectRead(n);
  if (size_ - begin_ < n) Refill(n);
  const std::span<const float> read(buffer_.data() + begin_, n);
  begin_ += n;
  return read;
}

inline bool RawSampler::Advance(std::size_t n) {
  if (n > samples_ - sample_) RejectRead(n);
  const bool starts_axis = sample_ == 0;
  sample_ += n;
  if (sample_ == samples_) sample_ = 0;  // the next read starts the next axis
  return starts_axis;
}

inline std::span<const float> RawSampler::NextWhite(std::size_t n) {
  Advance(n);
  return white_.Next(n);
}

}  // namespace mpcal::sim
