// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_log.h"

#include <string_view>

#include "estimators/base/config_error.h"

namespace mpcal::experiments {
namespace {

struct MemberKey {
  std::string_view member;
  std::string_view key;
};

// The members the study sets as its keys give them (SimulateLog's Options,
// IntegrationDesignOf), in the same unit.
constexpr MemberKey kMemberKeys[] = {
    {"positions", "positions"},
    {"samples_per_position", "samples_per_position"},
    {"sample_rate_hz", "sample_rate_hz"},
    {"gravity_mps2", "accelerometer.gravity_mps2"},
    {"motion.initial_static_s", "log.initial_static_s"},
    {"motion.motion_s", "log.motion_s"},
    {"motion.timestamp_jitter", "log.timestamp_jitter"},
    {"known_angle_turns", "positions"},
    {"known_angle_turns.turn_s", "log.known_angle_turn_s"},
};

}  // namespace

void ThrowAtStudyKey(const sim::LogOptionsError& error, const std::string& where) {
  for (const MemberKey& m : kMemberKeys) {
    if (m.member != error.member()) continue;
    throw ConfigError(where + ": key '" + std::string(m.key) + "': value '" +
                      error.value() + "': " + error.constraint());
  }
  throw error;
}

}  // namespace mpcal::experiments
