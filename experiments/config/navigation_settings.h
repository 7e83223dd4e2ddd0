// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The `navigation` section of a study file: the position error the calibration's
// residuals leave after an outage of each duration, for two scenarios
// (experiments/navigation/navigation_error.h has the physics): "stationary" (level,
// at rest, no turn) and "moving" (this section's speed, turn and mount). In SI.

#include <cstddef>
#include <vector>

#include "estimators/base/units.h"

namespace mpcal::experiments {

struct NavigationSettings {
  std::vector<double> durations_s;          // strictly ascending, each in (0, 3600]
  double speed_mps = 10.0;                  // V of the moving scenario, >= 0
  double turn_rad = DegToRad(90.0);         // its heading change before the outage
  double turn_rate_radps = DegToRad(30.0);  // the rate of that turn, > 0
  double mount_roll_rad = 0.0;              // the IMU's attitude in the moving
  double mount_pitch_rad = 0.0;             // vehicle, each within a right angle

  bool operator==(const NavigationSettings&) const = default;
};

// At most this many durations (each a cell of every statistic).
inline constexpr std::size_t kMaxNavigationDurations = 32;

}  // namespace mpcal::experiments
