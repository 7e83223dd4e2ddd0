// SPDX-License-Identifier: BSD-3-Clause
#include "sim/rig_first_order.h"

#include <cmath>
#include <stdexcept>

#include "estimators/base/number_text.h"

namespace mpcal::sim {

Eigen::Vector3d FirstOrderScaleFactorError(const Eigen::Vector3d& scale_factor,
                                           const RigErrors& rig, double rate_radps) {
  if (!std::isfinite(rate_radps) || rate_radps == 0.0) {
    throw std::invalid_argument("first-order rig error: rate_radps = " +
                                NumberText(rate_radps) + " must be finite and not 0");
  }
  double relative = rig.rate_error;
  if (rig.latitude_rad && !rig.both_directions) {
    relative += kEarthRateRadPerS * std::sin(*rig.latitude_rad) / rate_radps;
  }
  return (Eigen::Vector3d::Ones() + scale_factor) * relative;
}

bool ShiftsScaleFactors(const RigErrors& rig) {
  return rig.rate_error != 0.0 || rig.latitude_rad.has_value();
}

}  // namespace mpcal::sim
