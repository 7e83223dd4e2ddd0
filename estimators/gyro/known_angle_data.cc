// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/known_angle_data.h"

#include <stdexcept>
#include <string>

namespace mpcal::estimators {
namespace {

void CheckRange(const SampleRange& range, std::size_t samples, std::size_t least,
                const std::string& what) {
  if (!(range.end >= range.begin + least && range.end <= samples)) {
    throw std::invalid_argument(
        "KnownAngleDataFromRanges: " + what + " [" + std::to_string(range.begin) + ", " +
        std::to_string(range.end) + ") has fewer than " + std::to_string(least) +
        " samples or is past the " + std::to_string(samples) + " samples");
  }
}

}  // namespace

KnownAngleData KnownAngleDataFromRanges(std::span<const double> t,
                                        std::span<const Eigen::Vector3d> gyro,
                                        std::span<const SampleRange> rests,
                                        std::span<const RotationRange> rotations,
                                        double gyroscope_sigma) {
  if (gyro.size() != t.size()) {
    throw std::invalid_argument("KnownAngleDataFromRanges: " + std::to_string(t.size()) +
                                " times, " + std::to_string(gyro.size()) + " readings");
  }
  KnownAngleData data;
  data.gyroscope_sigma = gyroscope_sigma;
  for (std::size_t k = 0; k < rests.size(); ++k) {
    const SampleRange& r = rests[k];
    CheckRange(r, t.size(), 1, "rest " + std::to_string(k));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = r.begin; i < r.end; ++i) sum += gyro[i];
    const auto n = static_cast<int>(r.end - r.begin);
    data.rests.push_back({.mean = sum / n, .samples = n});
  }
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    const RotationRange& r = rotations[k];
    CheckRange(r.samples, t.size(), 2, "rotation " + std::to_string(k));
    KnownAngleRotation rotation{
        .t = {}, .readings = {}, .axis = r.axis, .angle_rad = r.angle_rad};
    rotation.t.assign(t.begin() + r.samples.begin, t.begin() + r.samples.end);
    rotation.readings.assign(gyro.begin() + r.samples.begin,
                             gyro.begin() + r.samples.end);
    data.rotations.push_back(std::move(rotation));
  }
  return data;
}

}  // namespace mpcal::estimators
