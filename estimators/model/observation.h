// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One static position of a calibration: the mean of the samples taken there.

#include <Eigen/Core>
#include <optional>

namespace mpcal::estimators {

struct StaticObservation {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // mean reading [sensor units]
  int sample_count = 0;                            // N >= 1 samples averaged
  double sigma = 0.0;  // per-sample noise std of each axis [sensor units], > 0
  // Unit direction of the reference in the sensor frame, when the orientation is
  // known (SPM, MSPM). The norm methods (MPM, MMPM) never read it.
  std::optional<Eigen::Vector3d> direction;

  // Variance of each axis of `mean`: sigma^2 / N (white noise, law of the mean).
  double MeanVariance() const { return sigma * sigma / sample_count; }
};

}  // namespace mpcal::estimators
