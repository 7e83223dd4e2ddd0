// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A study's log (mpcal simulate-log, the gyroscope by integration) is made of
// sim::LogOptions set from the study's keys; a member the log refuses is reported at
// the key it came from, in the study's words.

#include <string>

#include "sim/log_generator.h"

namespace mpcal::experiments {

// Throws ConfigError "<where>: key '<key>': value '<value>': <constraint>" for the key
// that sets `error`'s member ("motion.motion_s": log.motion_s). A member that no key
// sets in its own unit (the angles are in rad, their keys in deg) is the log's
// invariant, not the study's: `error` is thrown again.
[[noreturn]] void ThrowAtStudyKey(const sim::LogOptionsError& error,
                                  const std::string& where);

}  // namespace mpcal::experiments
