// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A tiny deterministic generator of recorded-log text for the tests of the log
// readers and the interval detectors (no sim/: experiments/logs must not need it).
//
// The true signal is piecewise constant: a list of dwells, each a value (a direction
// of gravity [g] for an accelerometer, a rate vector [deg/s] for a gyroscope) held for
// its duration, joined by smooth transitions of transition_s, a raised-cosine blend
//
//   value(u) = (1 - s) a + s b,   s = (1 - cos(pi u)) / 2,   u in [0, 1]
//
// (zero slope at both ends, like a hand or a table that starts and stops gently).
// The readings are integer counts: offset + counts_per_unit value + white Gaussian
// noise, rounded; the sample times are jittered, each period T (1 + U(-jitter,
// jitter)). The noise comes from std::mt19937_64 with the given seed (a test's
// fixed seed; std::normal_distribution is enough here).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace mpcal::experiments::testing {

struct Dwell {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  double duration_s = 0.0;  // 0: a transition there and on at once (a bump)
};

struct SyntheticOptions {
  double rate_hz = 100.0;
  double jitter = 0.1;  // of the period, either way
  double transition_s = 2.0;
  double offset_counts = 32768.0;
  Eigen::Vector3d bias_counts = Eigen::Vector3d::Zero();
  double counts_per_unit = 300.0;
  double noise_counts = 2.0;  // per sample, each axis
  std::uint64_t seed = 1;
};

struct TrueDwell {
  double start_s = 0.0;
  double end_s = 0.0;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

struct SyntheticLog {
  std::string text;               // "t,x,y,z" header, then one row per sample
  std::vector<TrueDwell> dwells;  // the true dwells, in order (bumps left out)
  double end_s = 0.0;             // the time of the last sample
};

SyntheticLog MakeSyntheticLog(const std::vector<Dwell>& dwells,
                              const SyntheticOptions& options);

// The reading offset + bias + counts_per_unit value without noise [counts].
Eigen::Vector3d TrueReading(const Eigen::Vector3d& value,
                            const SyntheticOptions& options);

}  // namespace mpcal::experiments::testing
