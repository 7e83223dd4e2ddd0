// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The monte_carlo study: one design point (Table 1). Outputs: summary.csv (the
// statistics of the trials done, also when interrupted), report.md, manifest.json,
// and with write_trials trials.csv.

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// Its one point.
std::vector<StudyPoint> MonteCarloStudyPoints(const StudyConfig& config);
StudyRun RunMonteCarloStudy(const StudyConfig& config, const RunStudyOptions& options);

}  // namespace mpcal::experiments
