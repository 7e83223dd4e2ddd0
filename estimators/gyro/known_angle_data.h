// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The data of the known-angle method (known_angle.h) from a log's gyroscope samples:
// one rest mean per static range and one rotation per rotation range, its samples
// as the range holds them (a range that starts and ends at rest: the samples at
// rest add b D, which the fit subtracts).

#include <Eigen/Core>
#include <span>

#include "estimators/gyro/integration_data.h"
#include "estimators/gyro/known_angle.h"

namespace mpcal::estimators {

struct RotationRange {
  SampleRange samples;  // [begin, end), at least 2 samples
  int axis = 0;         // the fixture's axis: 0, 1, 2
  double angle_rad = 0.0;
};

// Throws std::invalid_argument when the series differ in length or a range is empty,
// of one sample or past the samples.
KnownAngleData KnownAngleDataFromRanges(std::span<const double> t,
                                        std::span<const Eigen::Vector3d> gyro,
                                        std::span<const SampleRange> rests,
                                        std::span<const RotationRange> rotations,
                                        double gyroscope_sigma);

}  // namespace mpcal::estimators
