// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Synthetic static calibration data: one StaticObservation per position and trial.
//
// Per position (visit) i, in order, with N = N_i samples (the count of its mount:
// positions.samples, else samples_per_position; both visits of a mount share it):
//
//   x_i  = K u_i                      true input, ideal rig   [sensor units]
//          (sim/rig.h: pose error, turntable rate and Earth rate in general;
//          constant within a position, so the horizontal Earth rate enters raw
//          mode as its window mean: exact for the mean of unquantized samples,
//          and with quantization its variation within the window, at most
//          2 W cos(lat) = 1.5e-4 rad/s, is not resolved into the samples)
//   mu_i = T(xi) x_i + b              true mean reading       [Paper, Eq. (4)]
//   aggregate:  mean_i = mu_i + (sigma / sqrt(N)) z + c + M_i^GM + M_i^RW
//   raw:        mean_i = (1/N) sum_{k<N} Q(mu_i + c + sigma z_k + b_k + r_k)
//
// with sigma the white per-sample sigma, z, z_k ~ N(0, I_3), c the turn-on bias,
// b_k, r_k the Gauss-Markov and random-walk states, Q the quantization, and M_i the
// window means of those states drawn from their exact joint law (see
// sim/noise_process.h for the processes, the time base and the law). The states
// run through the whole trial, across the transition_s gaps between positions.
// The observation's sigma is the white per-sample sigma (the estimators' weight);
// the time-correlated noise, the turn-on bias and the quantization are not in it.
//
// Randomness is counter-based (see normal.h): every variate is a pure function of
// (seed, trial, sensor, position, sample), so the data of a trial do not depend on
// which thread makes it or in which order trials are made. Key (seed, trial);
// streams (position, sensor, tag) and the variate numbers within them:
//   aggregate white  z_i[axis] = FastNormals variate 3 i + axis of stream
//                    (0, sensor, kWhiteAggregate), one call for all positions (the
//                    fast transform's 1.5e-7 relative error and its 6.66 sigma tail
//                    cut are far below what any Monte Carlo resolves, and the
//                    precise transform would cost 3 us of the ~10 us a trial takes);
//   raw white        z_n[axis] = FastNormals variate axis * N + n of stream
//                    (i, sensor, kWhiteRaw), N = N_i;
//   aggregate GM/RW  FastNormals variate 9 i + 3 j + axis of stream (0, sensor,
//                    kBiasInstabilityAggregate | kRandomWalkAggregate), one call
//                    for all positions; j = 0 the entry variate (position 0: the
//                    start of the state; later: the gap from position i - 1),
//                    j = 1, 2 the window's z1, z2 (WindowLaw);
//   raw GM/RW        FastNormals variate axis * N + k of stream (i, sensor,
//                    kBiasInstabilityRaw | kRandomWalkRaw), N = N_i; k = 0 the
//                    entry, k >= 1 the innovation into sample k;
//   turn-on          c[axis] = turn_on_sigma * PreciseNormals variate axis of
//                    stream (0, sensor, kTurnOnBias), the same in both modes;
//   rig              the streams of sim/rig.h, the same in both modes.
// A process that is off draws nothing, and adding one leaves the others' bits
// unchanged. The aggregate variates do not depend on the counts; a window law is
// made once for each distinct N_i (CorrelatedProcess::windows), so a design whose
// positions all have N gives the bits of samples_per_position = N.

#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "estimators/model/observation.h"
#include "sim/noise_process.h"
#include "sim/normal.h"
#include "sim/position_set.h"
#include "sim/rig.h"
#include "sim/sensor_truth.h"

namespace mpcal::sim {

enum class NoiseGeneration {
  kAggregate,  // the position means from their exact joint law: O(positions)
  kRaw,        // every sample drawn, then averaged: O(positions * samples)
};

struct GeneratorOptions {
  SensorKind sensor = SensorKind::kAccelerometer;
  SensorTruth truth;
  PositionSet positions;  // the mounts u_k: nominal directions of the reference
  RigErrors rig;          // how the true inputs depart from them (sim/rig.h)
  // Reference magnitude with sign [sensor units]: gravity (m/s^2) or turntable rate
  // (rad/s, negative = the table turning the other way). Must be non-zero, finite.
  double reference = 0.0;
  // N of every position >= 1; not read when positions.samples gives each position's
  // count (one >= 1 per direction), which then wins.
  int samples_per_position = 0;
  NoiseGeneration mode = NoiseGeneration::kAggregate;
  // fs [Hz]: > 0 when truth.noise has a white density, a bias instability or a
  // random walk; 0 (not given) is allowed otherwise.
  double sample_rate_hz = 0.0;
  // Seconds without samples between the last sample of a position and the first
  // of the next (that step lasts 1/fs + transition_s), >= 0.
  double transition_s = 0.0;
};

// Raw generation stopped by GeneratorWorkspace::cancel: the trial is abandoned.
struct GenerationCancelled : std::runtime_error {
  GenerationCancelled() : std::runtime_error("raw generation cancelled") {}
};

// Scratch memory of one thread, reused across trials so that the trial loop never
// allocates. Its size does not grow with the sample counts: raw mode draws its
// variates into a RawSampler on the stack (27 KB) and needs here at most one
// chunk of samples (16 KB).
struct GeneratorWorkspace {
  // When set and true, raw generation throws GenerationCancelled within one chunk
  // of samples (a trial of 1e8 samples a position stops in microseconds, not
  // minutes); the bits of a trial that completes do not depend on it.
  const std::atomic<bool>* cancel = nullptr;
  std::vector<float> normals;               // aggregate white: 3 per position
  std::vector<float> bias_normals;          // aggregate Gauss-Markov: 9 per position
  std::vector<float> walk_normals;          // aggregate random walk: 9 per position
  std::vector<double> samples;              // raw: one chunk of one axis' samples
  RigWorkspace rig;                         // the rig's draws
  std::vector<Eigen::Vector3d> true_means;  // per visit, when the rig is random
};

class Generator {
 public:
  // Throws std::invalid_argument naming the bad field: positions empty or not unit
  // vectors, positions.samples neither empty nor one count >= 1 per direction,
  // samples_per_position < 1 without positions.samples, reference not finite or
  // zero, transition_s not finite or < 0, and what
  // ValidateNoiseModel (noise_process.h) rejects: a noise member not finite or < 0,
  // both white_sigma and a density, a bias instability without its tau,
  // sample_rate_hz not > 0 when a process needs it, and quantization in aggregate
  // mode ("quantization needs noise_generation: raw").
  explicit Generator(GeneratorOptions options);

  const GeneratorOptions& options() const { return options_; }
  // The visits: one per mount, two with rig.both_directions (sim/rig.h).
  int num_visits() const { return rig_.num_visits(); }
  // d_i of every visit, as the observations carry them.
  const std::vector<Eigen::Vector3d>& nominal_directions() const {
    return rig_.nominal_directions();
  }

  // The white per-sample sigma that every observation carries.
  double white_sigma() const { return noise_.white_sigma; }

  // N_i of every visit, as the observations carry them.
  const std::vector<int>& sample_counts() const { return rig_.visit_samples(); }

  // Fills out[0 .. num_positions) for (seed, trial): mean, sample count N_i, the
  // white per-sample sigma of the noise model and the nominal direction d_i. Throws
  // std::invalid_argument if out.size() != num_visits() or seed or trial does not fit
  // in 32 bits (MakeRandomKey). Allocates nothing once workspace has held this
  // generator's raw-mode buffer.
  void Generate(std::uint64_t seed, std::uint64_t trial,
                std::span<estimators::StaticObservation> out,
                GeneratorWorkspace& workspace) const;
  // The same for a sensor whose true parameters in this trial are `model` (a
  // population: the truth drawn per trial) in place of options().truth.model; the
  // noise, the rig and every variate are the same as Generate's, so a model equal to
  // options().truth.model gives Generate's bits.
  void Generate(std::uint64_t seed, std::uint64_t trial,
                const estimators::CalibrationModel& model,
                std::span<estimators::StaticObservation> out,
                GeneratorWorkspace& workspace) const;

 private:
  // The white-noise part of position i's mean, in each mode.
  // Aggregate mode draws all positions' variates at once into workspace.normals.
  void DrawAggregateVariates(const RandomKey& key, GeneratorWorkspace& workspace) const;
  Eigen::Vector3d AggregateWhiteNoise(int position,
                                      const GeneratorWorkspace& workspace) const;
  Eigen::Vector3d RawWhiteNoise(const RandomKey& key, int position,
                                const std::atomic<bool>* cancel) const;
  // The per-axis states of the time-correlated processes at the last sample of the
  // position before, carried through a trial.
  using States = std::array<AxisStates, 3>;
  // Position i's mean with the time-correlated noise, turn-on bias or quantization
  // (base = mu_i + c): aggregate from the window laws, raw from every sample.
  Eigen::Vector3d AggregateMean(int position, const Eigen::Vector3d& base,
                                const GeneratorWorkspace& workspace,
                                States& states) const;
  Eigen::Vector3d RawMean(const RandomKey& key, int position, const Eigen::Vector3d& base,
                          GeneratorWorkspace& workspace, States& states) const;
  void GenerateWhiteOnly(const RandomKey& key,
                         std::span<const Eigen::Vector3d> true_means,
                         std::span<estimators::StaticObservation> out,
                         GeneratorWorkspace& workspace) const;
  // Every position of trial `key` about the true means given.
  void GenerateAbout(const RandomKey& key, std::span<const Eigen::Vector3d> true_means,
                     std::span<estimators::StaticObservation> out,
                     GeneratorWorkspace& workspace) const;
  void CheckOut(std::span<const estimators::StaticObservation> out) const;
  void Fill(int position, const Eigen::Vector3d& mean,
            estimators::StaticObservation& o) const;
  int SamplesAt(int position) const {
    return rig_.visit_samples()[static_cast<std::size_t>(position)];
  }
  // T x_i + b of every visit of trial `key` into workspace.true_means.
  void ComputeTrueMeans(const RandomKey& key, const estimators::CalibrationModel& model,
                        GeneratorWorkspace& workspace) const;
  // The same, or the fixed true_means_ when the rig is not random.
  std::span<const Eigen::Vector3d> TrueMeans(const RandomKey& key,
                                             GeneratorWorkspace& workspace) const;

  GeneratorOptions options_;
  Rig rig_;
  std::vector<Eigen::Vector3d> true_means_;  // T x_i + b per visit (rig not random)
  SampleNoise noise_;           // white sigma per sample, Gauss-Markov, random walk, q
  std::vector<int> window_of_;  // per visit: its law in noise_.*.windows
  std::vector<double> white_mean_sd_;  // per visit: sigma / sqrt(N_i)
  // Anything beyond white noise: the white-only path is the Table 1 hot loop.
  bool white_only_ = true;
};

}  // namespace mpcal::sim
