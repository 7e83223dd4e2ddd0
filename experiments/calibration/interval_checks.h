// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Intervals the detector (or the user) found that are no pose of the sensor: the
// readings did not come from it. Each is rejected with its reason before the fit
// (which then fits the rest), and named: one such interval would otherwise sink the
// fit at every threshold, or bias it.
//
//   frozen    no axis changes at all within the interval (every sample alike: an
//             unplugged sensor reading 0, a logger repeating its last row) while the
//             intervals' median has noise on some axis (a noise-free log is not
//             frozen)
//   rail      (readings in counts) an axis reaches a full-scale code of a k-bit ADC,
//             0, 2^k - 1 or -2^(k-1) for k = 8 .. 32, that is also that column's
//             extreme over the whole log: the ADC saturates, the mean is clipped
//   norm      (an accelerometer in SI-like units, where the bias is small) |mean|
//             outside [1/2, 3/2] of the intervals' median |mean|: every pose reads
//             gravity, (1 + SF) K + b within the model's range (SF, b/K < 0.1)

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/calibration/log_units.h"
#include "experiments/logs/static_intervals.h"

namespace mpcal::experiments {

struct IntervalCheckOptions {
  LogSensor sensor = LogSensor::kAccelerometer;
  LogUnit units = LogUnit::kMps2;  // of `readings`
};

// Marks the used intervals that fail a check (used = false, reason), `readings`
// being the series as written the intervals index into; returns their indices.
std::vector<std::size_t> RejectForeignIntervals(std::vector<LogInterval>& intervals,
                                                std::span<const Eigen::Vector3d> readings,
                                                const IntervalCheckOptions& options);

// Beyond this angle an interval's measured direction is not its nominal one. The
// rough model of DirectionMismatch (one scale, a bias) leaves the sensor's own
// errors: within the model's range (SF differences up to 0.2, angles up to 5 deg)
// T^-1 u turns from u by at most ~11 deg; a fixture rotated by a few degrees adds
// ~5. The poses of SPM and cube26 lie 45 deg or more apart.
inline constexpr double kMaxDirectionErrorDeg = 20.0;

// SPM, MSPM: the nominal direction u_k of the reference (positions[k]) against what
// interval used[k] measured. A rough model l_k = a u_k + b (a scalar, b a vector, by
// least squares: b = mean l - a mean u, which for a balanced set such as SPM's six
// faces or cube26 is the mean reading whatever the order) gives the measured
// direction m_k = (l_k - b) / |l_k - b|; the first k with angle(m_k, u_k) >
// kMaxDirectionErrorDeg is described (interval, time span, the direction expected,
// the direction measured and the listed direction nearest to it). None when every
// interval agrees.
std::optional<std::string> DirectionMismatch(
    const std::vector<LogInterval>& intervals, const std::vector<std::size_t>& used,
    const std::vector<Eigen::Vector3d>& positions);

// "interval 3 (t = 120.1 .. 130 s)": how messages name intervals[i] (its index in
// intervals.csv: 0-based, in time order).
std::string IntervalName(const std::vector<LogInterval>& intervals, std::size_t i);

}  // namespace mpcal::experiments
