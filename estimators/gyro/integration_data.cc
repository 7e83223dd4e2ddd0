// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/integration_data.h"

#include <stdexcept>
#include <string>

namespace mpcal::estimators {
namespace {

Eigen::Vector3d Mean(std::span<const Eigen::Vector3d> x, const SampleRange& range) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = range.begin; i < range.end; ++i) sum += x[i];
  return sum / static_cast<double>(range.end - range.begin);
}

}  // namespace

IntegrationData IntegrationDataFromIntervals(std::span<const double> t,
                                             std::span<const Eigen::Vector3d> accel,
                                             std::span<const Eigen::Vector3d> gyro,
                                             std::span<const SampleRange> intervals,
                                             double accelerometer_sigma,
                                             double gyroscope_sigma) {
  if (accel.size() != t.size() || gyro.size() != t.size()) {
    throw std::invalid_argument(
        "IntegrationDataFromIntervals: " + std::to_string(t.size()) + " times, " +
        std::to_string(accel.size()) + " and " + std::to_string(gyro.size()) +
        " readings");
  }
  IntegrationData data;
  data.accelerometer_sigma = accelerometer_sigma;
  data.gyroscope_sigma = gyroscope_sigma;
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const SampleRange& range = intervals[k];
    const bool ordered = k == 0 || range.begin >= intervals[k - 1].end;
    if (!(range.begin < range.end && range.end <= t.size() && ordered)) {
      throw std::invalid_argument(
          "IntegrationDataFromIntervals: interval " + std::to_string(k) + " [" +
          std::to_string(range.begin) + ", " + std::to_string(range.end) +
          ") is empty, past the samples or before the one before it");
    }
    data.poses.push_back(
        StaticPose{.accelerometer_mean = Mean(accel, range),
                   .gyroscope_mean = Mean(gyro, range),
                   .samples = static_cast<int>(range.end - range.begin)});
    if (k == 0) continue;
    GyroMotion motion;
    for (std::size_t i = intervals[k - 1].end - 1; i <= range.begin; ++i) {
      motion.t.push_back(t[i]);
      motion.readings.push_back(gyro[i]);
    }
    data.motions.push_back(std::move(motion));
  }
  return data;
}

}  // namespace mpcal::estimators
