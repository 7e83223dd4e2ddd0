// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The points of a parameter_sweep study: the study as monte_carlo, with each value
// of `sweep.values` set to every key of `sweep.keys` (and each method of
// `sweep.methods`), applied as a patch to the value (study_patch.h).

#include <optional>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"

namespace mpcal::experiments {

// One point: the value, the method (absent when the sweep has none) and the
// monte_carlo study it runs, with the seed of the value's index (PointSeed), so
// that every method of a value sees the same data.
struct SweepPoint {
  std::string value;
  std::optional<estimators::Method> method;
  StudyConfig config;
};

// The points, values outer and methods inner, each validated as a study of its own.
// Throws KeyError at the sweep value that makes a point invalid, naming the rule.
std::vector<SweepPoint> ParameterSweepPoints(const StudyConfig& study);

// The leading column of a sweep's tables: the keys' common last part
// ("pose_error_deg"), else "value".
std::string SweepColumn(const ParameterSweepStudy& sweep);

}  // namespace mpcal::experiments
