#include "experiments/config/navigation_settings.h"

#include <cmath>

namespace mpcal::experiments {
namespace {

namespace cy = config_yaml;
using cy::Field;
using cy::NumberRule;

constexpr NumberRule kDuration{[](double x) { return x > 0.0 && x <= 3600.0; },
                               "must be in (0, 3600] s"};
constexpr NumberRule kSpeed{[](double x) { return x >= 0.0 && x <= 1000.0; },
                            "must be in [0, 1000] m/s"};
constexpr NumberRule kTurn{[](double x) { return std::abs(x) <= 360.0; },
                           "must be in [-360, 360] deg"};
constexpr NumberRule kTurnRate{[](double x) { return x > 0.0 && x <= 1000.0; },
                               "must be in (0, 1000] deg/s"};
constexpr NumberRule kTilt{[](double x) { return std::abs(x) < 90.0; },
                           "must be within (-90, 90) deg"};

void ReadOptional(const Field& section, const char* key, NumberRule rule, double& out) {
  const Field f = section.Child(key);
  if (f.present()) out = cy::ReadNumber(f, rule);
}

std::vector<double> ReadDurations(const Field& field) {
  const YAML::Node& node = field.node();
  if (!node.IsSequence() || node.size() == 0 || node.size() > kMaxNavigationDurations) {
    field.Fail("value '" + field.ValueText() + "': expected a list of 1 to " +
               std::to_string(kMaxNavigationDurations) + " durations [s]");
  }
  std::vector<double> durations;
  for (std::size_t i = 0; i < node.size(); ++i) {
    durations.push_back(cy::ReadNumber(field.Item(i), kDuration));
    if (i > 0 && durations[i] <= durations[i - 1]) {
      field.Item(i).FailValue("must exceed the one before");
    }
  }
  return durations;
}

}  // namespace

std::optional<NavigationSettings> ReadNavigationSettings(const Field& root) {
  const Field section = root.Child("navigation");
  if (!section.present()) return std::nullopt;
  NavigationSettings s;
  s.durations_s = ReadDurations(section.Child("durations_s"));
  ReadOptional(section, "speed_mps", kSpeed, s.speed_mps);
  ReadOptional(section, "turn_deg", kTurn, s.turn_deg);
  ReadOptional(section, "turn_rate_dps", kTurnRate, s.turn_rate_dps);
  ReadOptional(section, "mount_roll_deg", kTilt, s.mount_roll_deg);
  ReadOptional(section, "mount_pitch_deg", kTilt, s.mount_pitch_deg);
  return s;
}

}  // namespace mpcal::experiments
