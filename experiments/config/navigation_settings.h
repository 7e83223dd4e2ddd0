#pragma once
// The `navigation` section of a study file: the position error the calibration's
// residuals leave after an outage of each duration, for two scenarios
// (experiments/navigation/navigation_error.h has the physics): "stationary" (level,
// at rest, no turn) and "moving" (this section's speed, turn and mount).

#include <cstddef>
#include <optional>
#include <vector>

#include "experiments/config/config_yaml.h"

namespace mpcal::experiments {

struct NavigationSettings {
  std::vector<double> durations_s;  // strictly ascending, each in (0, 3600] [s]
  double speed_mps = 10.0;          // V of the moving scenario, >= 0
  double turn_deg = 90.0;           // its heading change before the outage
  double turn_rate_dps = 30.0;      // the rate of that turn, > 0
  double mount_roll_deg = 0.0;      // the IMU's attitude in the moving vehicle,
  double mount_pitch_deg = 0.0;     // each in (-90, 90)
};

// At most this many durations (each a cell of every statistic).
inline constexpr std::size_t kMaxNavigationDurations = 32;

// The `navigation` section of `root`; nullopt when absent. Throws ConfigError
// naming the key.
std::optional<NavigationSettings> ReadNavigationSettings(const config_yaml::Field& root);

}  // namespace mpcal::experiments
