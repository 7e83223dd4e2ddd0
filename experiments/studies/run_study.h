// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal run`: a study of any kind, by its kind (the variant of StudyConfig).

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// The design points of a study of any kind, as its run makes them.
std::vector<StudyPoint> StudyPoints(const StudyConfig& config);

StudyRun RunStudy(const StudyConfig& config, const RunStudyOptions& options);

}  // namespace mpcal::experiments
