// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The synthetic sensor: the true calibration parameters and the noise processes.

#include <cstdint>

#include "estimators/model/calibration_model.h"

namespace mpcal::sim {

enum class SensorKind : std::uint32_t { kAccelerometer = 0, kGyroscope = 1 };

// Noise of each axis, in sensor units (SI: m/s^2 or rad/s; "u" below). Every axis
// has its own, independent realisation of each process, with these parameters.
// Every member is zero (off) by default; a reading is
//
//   y_k = Q( mu + c + e_k + b_k + r_k )
//
//   e_k  white noise, per-sample sigma_d                                  [u]
//   b_k  bias instability: first-order Gauss-Markov, stationary            [u]
//   r_k  rate random walk, r = 0 at the first sample of the trial          [u]
//   c    turn-on bias: one N(0, sigma_on^2) per axis and trial             [u]
//   Q    quantization to the nearest multiple of the step (raw mode only)
//
// The time-based members discretise with the sample period dt = 1/fs
// (GeneratorOptions::sample_rate_hz), see sim/noise_process.h for the equations.
// Validated by ValidateNoiseModel (sim/noise_process.h).
struct NoiseModel {
  // White noise: give at most one of the two.
  double white_sigma = 0.0;  // per-sample standard deviation sigma_d [u], >= 0
  // Density N [u/sqrt(Hz)] in the IEEE 952 / Allan convention: the Allan deviation
  // of the white noise is N / sqrt(tau) (N^2 is the two-sided PSD level, the
  // one-sided PSD is 2 N^2), so the per-sample sigma is sigma_d = N sqrt(fs).
  double white_density_per_sqrt_hz = 0.0;
  // Bias instability, first-order Gauss-Markov: stationary standard deviation
  // sigma_b [u] and correlation time tau [s] (both > 0 when on).
  double bias_instability_sigma = 0.0;
  double bias_instability_tau_s = 0.0;
  // Rate random walk coefficient K [u/sqrt(s)] = [u/s/sqrt(Hz)]: Var r(t) = K^2 t,
  // Allan deviation K sqrt(tau / 3).
  double random_walk_per_sqrt_s = 0.0;
  double quantization_step = 0.0;  // q [u] (the LSB); needs NoiseGeneration::kRaw
  double turn_on_sigma = 0.0;      // sigma_on [u]

  bool operator==(const NoiseModel&) const = default;
};

struct SensorTruth {
  estimators::CalibrationModel model;
  NoiseModel noise;
};

}  // namespace mpcal::sim
