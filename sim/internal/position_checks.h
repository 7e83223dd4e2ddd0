// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The one check of a position set that a generator is given: at least one direction,
// each a finite unit vector (estimators/model/unit_vector.h).

#include <string_view>

#include "sim/position_set.h"

namespace mpcal::sim {

// Throws std::invalid_argument "<owner>.positions... = <value>: <constraint>", owner
// the options struct that holds the set ("GeneratorOptions", "LogOptions").
void ValidatePositionSet(const PositionSet& positions, std::string_view owner);

}  // namespace mpcal::sim
