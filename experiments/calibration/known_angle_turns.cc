// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/known_angle_turns.h"

#include <algorithm>
#include <cmath>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/units.h"
#include "estimators/gyro/segment_integral.h"

namespace mpcal::experiments {
namespace {

constexpr double kTurnTolerance = 0.25;  // (T)
constexpr double kRestMultiplier = 5.0;  // of the gyroscope's detector

// S - b0 D over the samples of `range`.
Eigen::Vector3d TurnIntegral(std::span<const double> t,
                             std::span<const Eigen::Vector3d> gyro,
                             const estimators::SampleRange& range,
                             const Eigen::Vector3d& rest_rate) {
  const auto n = static_cast<std::ptrdiff_t>(range.end - range.begin);
  const auto first = static_cast<std::ptrdiff_t>(range.begin);
  const std::span<const double> ts = t.subspan(first, n);
  return estimators::TrapezoidIntegral(ts, gyro.subspan(first, n)) -
         rest_rate * (ts.back() - ts.front());
}

int LargestAxis(const Eigen::Vector3d& s) {
  int axis = 0;
  s.cwiseAbs().maxCoeff(&axis);
  return axis;
}

// (T) for axis c.
bool IsTurn(const Eigen::Vector3d& s, int c, double angle) {
  for (int j = 0; j < 3; ++j) {
    const double off = j == c ? std::abs(std::abs(s[j]) - angle) : std::abs(s[j]);
    if (off > kTurnTolerance * angle) return false;
  }
  return true;
}

}  // namespace

std::vector<KnownAngleTurn> GivenTurns(std::span<const double> t,
                                       std::span<const Eigen::Vector3d> gyro_si,
                                       std::span<const RotationInterval> intervals,
                                       const Eigen::Vector3d& rest_rate, double angle_rad,
                                       const std::string& source) {
  std::vector<KnownAngleTurn> turns;
  for (const RotationInterval& in : intervals) {
    const auto begin = std::lower_bound(t.begin(), t.end(), in.start_s) - t.begin();
    const auto end = std::upper_bound(t.begin(), t.end(), in.end_s) - t.begin();
    const std::string at = source + ": section '" + in.name + "' of --intervals";
    if (end - begin < 2) throw ConfigError(at + ": fewer than 2 samples of the log");
    const estimators::SampleRange range{static_cast<std::size_t>(begin),
                                        static_cast<std::size_t>(end)};
    const Eigen::Vector3d s = TurnIntegral(t, gyro_si, range, rest_rate);
    const int largest = LargestAxis(s);
    if (largest != in.axis) {
      throw ConfigError(
          at + ": the gyroscope turned most about " + std::string(1, "xyz"[largest]) +
          " (" + ReadableNumber(RadToDeg(s[largest])) + " deg), not about its own axis " +
          std::string(1, "xyz"[in.axis]));
    }
    turns.push_back({.name = in.name,
                     .range = {.samples = range,
                               .axis = in.axis,
                               .angle_rad = std::copysign(angle_rad, s[in.axis])},
                     .start_s = t[range.begin],
                     .end_s = t[range.end - 1]});
  }
  return turns;
}

FoundTurnSet FoundTurns(std::span<const double> t,
                        std::span<const Eigen::Vector3d> gyro_si,
                        const IntervalOptions& detection, double angle_rad,
                        const std::string& source) {
  const MovingVarianceDetector detector(t, gyro_si, detection, source);
  FoundTurnSet found;
  for (const LogInterval& in : detector.StaticIntervals(kRestMultiplier)) {
    if (in.used) found.rests.push_back({in.begin, in.end});
  }
  const Eigen::Vector3d rest_rate = RestRate(gyro_si, found.rests);
  for (std::size_t k = 0; k + 1 < found.rests.size(); ++k) {
    const estimators::SampleRange range{found.rests[k].end - 1,
                                        found.rests[k + 1].begin + 1};
    const Eigen::Vector3d s = TurnIntegral(t, gyro_si, range, rest_rate);
    const int c = LargestAxis(s);
    if (!IsTurn(s, c, angle_rad)) continue;
    found.turns.push_back({.name = "turn " + std::to_string(found.turns.size() + 1),
                           .range = {.samples = range,
                                     .axis = c,
                                     .angle_rad = std::copysign(angle_rad, s[c])},
                           .start_s = t[range.begin],
                           .end_s = t[range.end - 1]});
  }
  return found;
}

Eigen::Vector3d RestRate(std::span<const Eigen::Vector3d> gyro_si,
                         std::span<const estimators::SampleRange> rests) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const estimators::SampleRange& r : rests) {
    for (std::size_t i = r.begin; i < r.end; ++i) sum += gyro_si[i];
    n += r.end - r.begin;
  }
  return n > 0 ? Eigen::Vector3d(sum / static_cast<double>(n)) : Eigen::Vector3d::Zero();
}

}  // namespace mpcal::experiments
