// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The data of the integration method (gyro_integration.h) from a log's samples and
// its static intervals: one pose per interval (both sensors' means over it) and
// one motion between each two consecutive intervals, the gyro's samples from the
// last sample of the first to the first of the next (the whole motion, and the two
// rest samples that bound it).

#include <Eigen/Core>
#include <cstddef>
#include <span>

#include "estimators/gyro/gyro_integration.h"

namespace mpcal::estimators {

struct SampleRange {
  std::size_t begin = 0, end = 0;  // samples [begin, end), begin < end
};

// Throws std::invalid_argument when the series differ in length, or an interval is
// empty, out of range or not after the one before it (they may touch).
IntegrationData IntegrationDataFromIntervals(std::span<const double> t,
                                             std::span<const Eigen::Vector3d> accel,
                                             std::span<const Eigen::Vector3d> gyro,
                                             std::span<const SampleRange> intervals,
                                             double accelerometer_sigma,
                                             double gyroscope_sigma);

}  // namespace mpcal::estimators
