#pragma once
// Synthetic static calibration data: one StaticObservation per position and trial.
//
// Per position i, with u_i the unit direction, K the reference and N samples:
//
//   x_i  = K u_i                      true input              [sensor units]
//   mu_i = T(xi) x_i + b              true mean reading       [Paper, Eq. (4)]
//   aggregate:  mean_i = mu_i + (sigma / sqrt(N)) z,  z ~ N(0, I_3)
//   raw:        mean_i = mu_i + sigma (1/N) sum_{n<N} z_n,  z_n ~ N(0, I_3)
//
// Randomness is counter-based (see normal.h): every variate is a pure function of
// (seed, trial, sensor, position, sample), so the data of a trial do not depend on
// which thread makes it or in which order trials are made. Key (seed, trial);
// aggregate z_i[axis] = FastNormals variate 3 i + axis of stream (0, sensor,
// kWhiteAggregate), one call for all positions (the fast transform's 1.5e-7
// relative error and its 6.66 sigma tail cut are far below what any Monte Carlo
// resolves, and the precise transform would cost 3 us of the ~10 us a trial takes);
// raw z_n[axis] = FastNormals variate axis * N + n of stream (i, sensor, kWhiteRaw).

#include <cstdint>
#include <span>
#include <vector>

#include "estimators/observation.h"
#include "sim/normal.h"
#include "sim/position_set.h"
#include "sim/sensor_truth.h"

namespace mpcal::sim {

enum class NoiseGeneration {
  kAggregate,  // the position mean from its exact law, N(mu, sigma^2/N I): O(positions)
  kRaw,        // every sample drawn, then averaged: O(positions * samples)
};

struct GeneratorOptions {
  SensorKind sensor = SensorKind::kAccelerometer;
  SensorTruth truth;
  PositionSet positions;       // true directions of the reference
  // Reference magnitude with sign [sensor units]: gravity (m/s^2) or turntable rate
  // (rad/s, negative = the table turning the other way). Must be non-zero, finite.
  double reference = 0.0;
  int samples_per_position = 0;  // >= 1
  NoiseGeneration mode = NoiseGeneration::kAggregate;
};

// Scratch memory of one thread for raw mode (3 N floats); reuse it across trials so
// that the trial loop never allocates.
struct GeneratorWorkspace {
  std::vector<float> normals;
};

class Generator {
 public:
  // Throws std::invalid_argument naming the bad field: positions empty or not unit
  // vectors, reference not finite or zero, samples_per_position < 1,
  // truth.noise.white_sigma not finite or < 0, truth.model.xi not finite.
  explicit Generator(GeneratorOptions options);

  const GeneratorOptions& options() const { return options_; }
  int num_positions() const {
    return static_cast<int>(options_.positions.directions.size());
  }

  // Fills out[0 .. num_positions) for (seed, trial): mean, sample count, the
  // per-sample sigma of the noise model and the nominal direction (= the true one
  // for now). Throws std::invalid_argument if out.size() != num_positions() or
  // seed or trial does not fit in 32 bits (MakeRandomKey). Allocates nothing once
  // workspace has held this generator's raw-mode buffer.
  void Generate(std::uint64_t seed, std::uint64_t trial,
                std::span<estimators::StaticObservation> out,
                GeneratorWorkspace& workspace) const;

 private:
  // The white-noise part of position i's mean, in each mode.
  // Aggregate mode draws all positions' variates at once into workspace.normals.
  void DrawAggregateVariates(const RandomKey& key, GeneratorWorkspace& workspace) const;
  Eigen::Vector3d AggregateWhiteNoise(int position, const GeneratorWorkspace& workspace) const;
  Eigen::Vector3d RawWhiteNoise(const RandomKey& key, int position,
                                GeneratorWorkspace& workspace) const;

  GeneratorOptions options_;
  std::vector<Eigen::Vector3d> true_means_;  // T (reference * u_i) + b, per position
};

}  // namespace mpcal::sim
