#include "experiments/config/study_schema.h"

#include <array>

namespace mpcal::experiments {
namespace {

using config_yaml::KeySchema;

// Every noise key is optional (off by default); ReadNoise says which are needed.
template <sim::SensorKind kSensor>
constexpr std::array<KeySchema, std::size(kNoiseKeyNames)> NoiseKeys() {
  std::array<KeySchema, std::size(kNoiseKeyNames)> keys{};
  for (std::size_t k = 0; k < keys.size(); ++k) {
    keys[k] = {.name = kSensor == sim::SensorKind::kAccelerometer
                           ? kNoiseKeyNames[k].accelerometer
                           : kNoiseKeyNames[k].gyroscope,
               .required = false};
  }
  return keys;
}
constexpr auto kAccelerometerNoiseKeys = NoiseKeys<sim::SensorKind::kAccelerometer>();
constexpr auto kGyroscopeNoiseKeys = NoiseKeys<sim::SensorKind::kGyroscope>();

// The calibration rig (sim/rig.h); every key optional, all off by default.
constexpr KeySchema kAccelerometerRigKeys[] = {
    {.name = "pose_error_deg", .required = false},
};
constexpr KeySchema kGyroscopeRigKeys[] = {
    {.name = "pose_error_deg", .required = false},
    {.name = "rate_error_ppm", .required = false},
    {.name = "rate_jitter_ppm", .required = false},
    {.name = "both_directions", .required = false},
    {.name = "site_latitude_deg", .required = false},
};

// The truth's spread over a population and the spec: the truth keys, each optional.
constexpr KeySchema kAccelerometerParameterKeys[] = {
    {.name = "scale_factor", .required = false},
    {.name = "bias_mg", .required = false},
    {.name = "nonorthogonality_deg", .required = false},
};
constexpr KeySchema kGyroscopeParameterKeys[] = {
    {.name = "scale_factor", .required = false},
    {.name = "bias_dps", .required = false},
    {.name = "nonorthogonality_deg", .required = false},
};

constexpr KeySchema kAccelerometerKeys[] = {
    {.name = "method"},
    {.name = "weighting", .required = false},
    {.name = "gravity_mps2", .required = false},
    {.name = "scale_factor"},
    {.name = "bias_mg"},
    {.name = "nonorthogonality_deg"},
    {.name = "noise", .children = kAccelerometerNoiseKeys},
    {.name = "rig", .required = false, .children = kAccelerometerRigKeys},
    {.name = "population_sd", .required = false, .children = kAccelerometerParameterKeys},
    {.name = "spec", .required = false, .children = kAccelerometerParameterKeys},
};
constexpr KeySchema kGyroscopeKeys[] = {
    {.name = "method"},
    {.name = "weighting", .required = false},
    {.name = "turntable_rate_dps"},
    {.name = "scale_factor"},
    {.name = "bias_dps"},
    {.name = "nonorthogonality_deg"},
    {.name = "frame_rotation_deg", .required = false},
    {.name = "noise", .children = kGyroscopeNoiseKeys},
    {.name = "rig", .required = false, .children = kGyroscopeRigKeys},
    {.name = "population_sd", .required = false, .children = kGyroscopeParameterKeys},
    {.name = "spec", .required = false, .children = kGyroscopeParameterKeys},
};

constexpr KeySchema kSweepKeys[] = {
    {.name = "keys"},
    {.name = "values"},
    {.name = "methods", .required = false},
};

// `mpcal simulate-log`: the recorded log of one trial (config/log_settings.h).
constexpr KeySchema kLogKeys[] = {
    {.name = "initial_static_s", .required = false},
    {.name = "motion_s", .required = false},
    {.name = "handheld_deg", .required = false},
    {.name = "twist_deg", .required = false},
    {.name = "timestamp_jitter", .required = false},
    {.name = "adc_offset_counts", .required = false},
    {.name = "accelerometer_counts_per_mps2", .required = false},
    {.name = "gyroscope_counts_per_dps", .required = false},
};

// The position error of the residuals after an outage (config/navigation_settings.h).
constexpr KeySchema kNavigationKeys[] = {
    {.name = "durations_s"},
    {.name = "speed_mps", .required = false},
    {.name = "turn_deg", .required = false},
    {.name = "turn_rate_dps", .required = false},
    {.name = "mount_roll_deg", .required = false},
    {.name = "mount_pitch_deg", .required = false},
};

constexpr KeySchema kStudyKeys[] = {
    {.name = "study"},
    {.name = "name"},
    {.name = "trials"},
    {.name = "seed"},
    {.name = "noise_generation"},
    {.name = "positions"},
    {.name = "samples_per_position", .required = false},
    {.name = "trials_at_samples_per_position", .required = false},
    {.name = "total_samples", .required = false},
    {.name = "sample_rate_hz"},
    {.name = "transition_s", .required = false},
    {.name = "write_trials", .required = false},
    {.name = "allow_unidentifiable", .required = false},
    {.name = "max_failure_fraction", .required = false},
    {.name = "sweep", .required = false, .children = kSweepKeys},
    {.name = "log", .required = false, .children = kLogKeys},
    {.name = "navigation", .required = false, .children = kNavigationKeys},
    {.name = "accelerometer", .required = false, .children = kAccelerometerKeys},
    {.name = "gyroscope", .required = false, .children = kGyroscopeKeys},
};

void AppendPaths(std::span<const KeySchema> schema, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (const KeySchema& k : schema) {
    const std::string path =
        prefix.empty() ? std::string(k.name) : prefix + "." + std::string(k.name);
    if (k.is_section()) {
      AppendPaths(k.children, path, out);
    } else {
      out.push_back(path);
    }
  }
}

}  // namespace

std::string_view NoiseKeyOf(sim::SensorKind sensor, NoiseKey key) {
  for (const NoiseKeyName& n : kNoiseKeyNames) {
    if (n.key == key) {
      return sensor == sim::SensorKind::kAccelerometer ? n.accelerometer : n.gyroscope;
    }
  }
  return {};
}

std::span<const KeySchema> StudyKeys() { return kStudyKeys; }

std::vector<std::string> SchemaKeyPaths() {
  std::vector<std::string> paths;
  AppendPaths(kStudyKeys, "", paths);
  return paths;
}

}  // namespace mpcal::experiments
