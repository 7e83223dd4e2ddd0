// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The sample_size_sweep study ([Paper, Fig. 3, Fig. 2b]): the monte_carlo study at
// every samples_per_position of a grid, with the bound at each N, and the log-log
// slope of the RMS error against N per parameter.
//
// Each grid point runs with its own seed (PointSeed, config/study_config.h), so the Monte
// Carlo errors of different N are independent (with one seed, aggregate mode would
// scale the same variates by 1/sqrt(N) and the curve would be exactly straight,
// hiding the scatter that the slope's interval must account for).
//
// Outputs: summary.csv (a leading samples_per_position column), slopes.csv,
// trials.csv (every fit at trials_at_samples_per_position), report.md, manifest.json.

#include <cstdint>

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// A point per samples_per_position, in the grid's order.
std::vector<StudyPoint> SampleSizeSweepStudyPoints(const StudyConfig& config);
// The leading column of its tables: {"samples_per_position"}.
std::vector<std::string> SampleSizeSweepLeadingNames();
StudyRun RunSampleSizeSweep(const StudyConfig& config, const RunStudyOptions& options);

}  // namespace mpcal::experiments
