// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/interval_checks.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

constexpr char kAxisNames[] = "xyz";

// 0, 2^k - 1 or -2^(k-1) for k = 8 .. 32: a full-scale code of a k-bit ADC.
bool FullScaleCode(double value) {
  if (value == 0.0) return true;
  for (int k = 8; k <= 32; ++k) {
    const double top = std::ldexp(1.0, k) - 1.0;
    if (value == top || value == -std::ldexp(1.0, k - 1)) return true;
  }
  return false;
}

// The smallest and largest reading of each axis over the whole log.
struct Extremes {
  Eigen::Vector3d low, high;
};
Extremes ExtremesOf(std::span<const Eigen::Vector3d> x) {
  Extremes e{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  for (const Eigen::Vector3d& v : x) {
    e.low = e.low.cwiseMin(v);
    e.high = e.high.cwiseMax(v);
  }
  return e;
}

std::optional<std::string> RailReason(const LogInterval& in,
                                      std::span<const Eigen::Vector3d> x,
                                      const Extremes& log) {
  for (int a = 0; a < 3; ++a) {
    for (const double rail : {log.low[a], log.high[a]}) {
      if (!FullScaleCode(rail)) continue;
      for (std::size_t i = in.begin; i < in.end; ++i) {
        if (x[i][a] == rail) {
          return std::string("axis ") + kAxisNames[a] + " reads " + FormatNumber(rail) +
                 " counts, the ADC rail (the log's extreme, a full-scale code): the "
                 "sensor saturates in this pose and its mean is clipped";
        }
      }
    }
  }
  return std::nullopt;
}

// Every sample of the interval alike, as written.
bool Frozen(const LogInterval& in, std::span<const Eigen::Vector3d> x) {
  for (std::size_t i = in.begin + 1; i < in.end; ++i) {
    if (x[i] != x[in.begin]) return false;
  }
  return true;
}

double Median(std::vector<double> v) {
  const auto middle = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), middle, v.end());
  return *middle;
}

// A measured direction to three decimals, for messages.
Eigen::Vector3d RoundedDirection(const Eigen::Vector3d& m) {
  return (1e3 * m).array().round().matrix() / 1e3;
}

bool SiLike(LogUnit units) { return units != LogUnit::kCounts; }

}  // namespace

std::string IntervalName(const std::vector<LogInterval>& intervals, std::size_t i) {
  return "interval " + std::to_string(i) + " (t = " + FormatNumber(intervals[i].start_s) +
         " .. " + FormatNumber(intervals[i].end_s) + " s)";
}

std::vector<std::size_t> RejectForeignIntervals(std::vector<LogInterval>& intervals,
                                                std::span<const Eigen::Vector3d> readings,
                                                const IntervalCheckOptions& options) {
  std::vector<double> noise, norms;
  for (const LogInterval& in : intervals) {
    if (!in.used) continue;
    noise.push_back(in.std.maxCoeff());
    norms.push_back(in.mean.norm());
  }
  std::vector<std::size_t> rejected;
  if (noise.empty()) return rejected;
  // Noise-free readings in SI still scatter by rounding, ~1e-16 of their size.
  const double norm = Median(norms);
  const bool noisy = Median(noise) > 1e-9 * norm;
  const Extremes extremes = ExtremesOf(readings);
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    LogInterval& in = intervals[i];
    if (!in.used) continue;
    std::optional<std::string> reason;
    if (noisy && Frozen(in, readings)) {
      reason = "frozen: every sample reads " + VectorText(readings[in.begin]) +
               " (no noise on any axis, where the other intervals have): the readings "
               "did not come from the sensor (unplugged?)";
    } else if (options.units == LogUnit::kCounts) {
      reason = RailReason(in, readings, extremes);
    }
    if (!reason && options.sensor == LogSensor::kAccelerometer && SiLike(options.units)) {
      const double r = in.mean.norm() / norm;
      if (!(r >= 0.5 && r <= 1.5)) {
        reason = "|mean| " + ReadableNumber(in.mean.norm()) + " is " + ReadableNumber(r) +
                 " times the intervals' median " + ReadableNumber(norm) +
                 ": not a pose under gravity";
      }
    }
    if (!reason) continue;
    in.used = false;
    in.reason = *reason;
    rejected.push_back(i);
  }
  return rejected;
}

std::optional<std::string> DirectionMismatch(
    const std::vector<LogInterval>& intervals, const std::vector<std::size_t>& used,
    const std::vector<Eigen::Vector3d>& positions) {
  const std::size_t n = used.size();
  if (n == 0 || positions.size() != n) return std::nullopt;
  Eigen::Vector3d mean_u = Eigen::Vector3d::Zero(), mean_l = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    mean_u += positions[k].normalized();
    mean_l += intervals[used[k]].mean;
  }
  mean_u /= static_cast<double>(n);
  mean_l /= static_cast<double>(n);
  double uu = 0.0, ul = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d du = positions[k].normalized() - mean_u;
    uu += du.squaredNorm();
    ul += du.dot(intervals[used[k]].mean - mean_l);
  }
  const double a = uu > 0.0 ? ul / uu : 0.0;
  const Eigen::Vector3d b = mean_l - a * mean_u;
  const double limit = std::cos(kMaxDirectionErrorDeg * kRadPerDeg);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d u = positions[k].normalized();
    const Eigen::Vector3d m = (intervals[used[k]].mean - b).normalized();
    if (m.dot(u) >= limit) continue;
    std::size_t nearest = 0;
    for (std::size_t j = 1; j < n; ++j) {
      if (m.dot(positions[j].normalized()) > m.dot(positions[nearest].normalized())) {
        nearest = j;
      }
    }
    return IntervalName(intervals, used[k]) + " reads the direction " +
           VectorText(RoundedDirection(m)) + ", " +
           FormatNumber(
               std::round(RadToDeg(std::acos(std::clamp(m.dot(u), -1.0, 1.0))))) +
           " deg from direction " + std::to_string(k + 1) + " of --positions, " +
           VectorText(RoundedDirection(u)) + " (more than " +
           NumberText(kMaxDirectionErrorDeg) + " deg); it looks like direction " +
           std::to_string(nearest + 1) + ", " +
           VectorText(RoundedDirection(positions[nearest].normalized())) +
           ": --positions lists one direction per interval, in the order the poses "
           "were visited";
  }
  return std::nullopt;
}

}  // namespace mpcal::experiments
