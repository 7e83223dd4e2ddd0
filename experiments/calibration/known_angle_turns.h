// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The turns of the known-angle method (estimators/gyro/known_angle.h) in a log:
// given as intervals (an imucal section list's x_rot, y_rot, z_rot), or found
// between two consecutive rests.
//
// Each turn's angle has the known magnitude |theta| (--rotation-angle-deg) and the
// sense of its integral about its axis, S_c - b0_c D, b0 the rests' mean rate: a turn
// either way is a turn of that angle, and both senses about one axis are two turns.
//
// Found: the accelerometer cannot see a turn about the vertical (gravity stays put),
// so the rests are the gyroscope's own: the moving-variance detector
// (logs/static_intervals.h) on its readings at a multiplier of 5 of its init
// stretch's noise (a turn's rate is hundreds of times that), the intervals it
// keeps, each less half a window at a border. The motion between rests k and k+1
// (from the last sample of the one to the first of the next) is a turn about axis c
// when its integral S - b0 D reads |theta| on c and nothing on the others, to 25 %:
//
//   | |S_c| - |theta| | <= 0.25 |theta|,   |S_j| <= 0.25 |theta| (j != c)        (T)
//
// A gyroscope's scale and misalignment errors and a mounting rotation of a few
// degrees move S by a few percent; a reorientation between faces integrates to a
// quarter or half turn about some axis, which (T) refuses for a full turn.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "estimators/gyro/known_angle_data.h"
#include "experiments/calibration/calibration_request.h"
#include "experiments/logs/static_intervals.h"

namespace mpcal::experiments {

struct KnownAngleTurn {
  std::string name;  // the section's, or "turn <k>" of a found one
  estimators::RotationRange range;
  double start_s = 0.0, end_s = 0.0;
};

// The given intervals' turns. Throws ConfigError naming `source` (the log) and the
// section: an
// interval with fewer than 2 samples of the log, or whose integral is largest about
// another axis than its own.
std::vector<KnownAngleTurn> GivenTurns(std::span<const double> t,
                                       std::span<const Eigen::Vector3d> gyro_si,
                                       std::span<const RotationInterval> intervals,
                                       const Eigen::Vector3d& rest_rate, double angle_rad,
                                       const std::string& source);

// The gyroscope's rests, and the motions between them that are turns by (T), in time
// order. Throws what MovingVarianceDetector throws (ConfigError naming `source`).
struct FoundTurnSet {
  std::vector<estimators::SampleRange> rests;
  std::vector<KnownAngleTurn> turns;
};
FoundTurnSet FoundTurns(std::span<const double> t,
                        std::span<const Eigen::Vector3d> gyro_si,
                        const IntervalOptions& detection, double angle_rad,
                        const std::string& source);

// b0: the rests' mean rate, weighted by their samples.
Eigen::Vector3d RestRate(std::span<const Eigen::Vector3d> gyro_si,
                         std::span<const estimators::SampleRange> rests);

}  // namespace mpcal::experiments
