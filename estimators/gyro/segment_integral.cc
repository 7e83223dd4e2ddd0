// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/segment_integral.h"

#include <stdexcept>
#include <string>

namespace mpcal::estimators {

std::vector<double> TrapezoidWeights(std::span<const double> t) {
  if (t.size() < 2) {
    throw std::invalid_argument("TrapezoidWeights: " + std::to_string(t.size()) +
                                " times: at least 2 needed");
  }
  std::vector<double> a(t.size(), 0.0);
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    const double h = t[j + 1] - t[j];
    if (!(h > 0.0)) {
      throw std::invalid_argument("TrapezoidWeights: time " + std::to_string(j + 1) +
                                  " does not increase");
    }
    a[j] += 0.5 * h;
    a[j + 1] += 0.5 * h;
  }
  return a;
}

Eigen::Vector3d TrapezoidIntegral(std::span<const double> t,
                                  std::span<const Eigen::Vector3d> readings) {
  if (readings.size() != t.size()) {
    throw std::invalid_argument("TrapezoidIntegral: " + std::to_string(t.size()) +
                                " times, " + std::to_string(readings.size()) +
                                " readings");
  }
  const std::vector<double> a = TrapezoidWeights(t);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < a.size(); ++j) sum += a[j] * readings[j];
  return sum;
}

}  // namespace mpcal::estimators
