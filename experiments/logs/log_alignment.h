// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Two logs of one IMU on their own clocks (separate accelerometer and gyroscope files,
// as imu_tk takes them, at other times or rates) made one: the second's readings
// linearly interpolated onto the first's times,
//
//   y(t) = y_k + (t - t_k) / (t_{k+1} - t_k) (y_{k+1} - y_k),  t_k <= t <= t_{k+1}  (L)
//
// whose error for a signal with a bounded second derivative is at most
// h^2 / 8 max|y''| over the step h = t_{k+1} - t_k [deBoor2001, Ch. II (2.6)]: for a
// hand-turned gyroscope (|omega''| ~ 50 rad/s^3) at 100 Hz, 6e-4 rad/s. Its white
// noise is the weighted mean of two samples', of variance ((1-l)^2 + l^2) sigma^2,
// l = (t - t_k) / h: between half and all of a sample's.
//
// The first log's rows outside the second's time span are dropped (they would need
// extrapolation); so is nothing else.

#include <cstddef>
#include <string>

#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

// The longest step of the second log that (L) bridges, in its median periods: a
// dropped row or two (a glitch, timestamp jitter), not a pause of the logger.
inline constexpr double kMaxBridgedPeriods = 4.0;

// Appends `other`'s series (its columns and readings, interpolated by (L)) to `base`,
// keeping base's rows within other's time span. Throws ConfigError naming both files
// when fewer than 2 rows of base are within that span, and naming the line of base
// and the lines of other around it when a step of other longer than
// kMaxBridgedPeriods of its median period holds a row of base.
void AppendInterpolated(RecordedLog& base, const RecordedLog& other);

}  // namespace mpcal::experiments
