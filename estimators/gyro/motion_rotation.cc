// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/motion_rotation.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/internal/rotation_integration.h"

namespace mpcal::estimators {

Eigen::Quaterniond MotionRotation(std::span<const double> t,
                                  std::span<const Eigen::Vector3d> rate_radps) {
  if (rate_radps.size() != t.size()) {
    throw std::invalid_argument("MotionRotation: " + std::to_string(t.size()) +
                                " times and " + std::to_string(rate_radps.size()) +
                                " rates; expected one rate per time");
  }
  const std::vector<MidpointStencil> stencils = MidpointStencils(t);
  const std::vector<Eigen::Vector3d> midpoints = MidpointValues(stencils, rate_radps);
  return IntegrateRotation(t, rate_radps, midpoints);
}

}  // namespace mpcal::estimators
