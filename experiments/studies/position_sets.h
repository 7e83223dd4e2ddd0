// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The position_sets study: the same sensor and method over several position sets,
// at equal samples per position or (total_samples) at equal total measuring time.
// Each set is scored before any trial (rank, unobservable parameters, the scaled D-,
// A-, E-criteria and condition number, estimators/design/design_scores.h) and then run as
// a monte_carlo point with its own seed, so the Monte Carlo RMS can be set against the
// bound of every observable set.
//
// Outputs: summary.csv (a leading position_set column), criteria.csv,
// directions.csv (for the figure), trials.csv, report.md, manifest.json.

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// A point per position set, in the study's order.
std::vector<StudyPoint> PositionSetsStudyPoints(const StudyConfig& config);
// The leading column of its tables: {"position_set"}.
std::vector<std::string> PositionSetsLeadingNames();
StudyRun RunPositionSets(const StudyConfig& config, const RunStudyOptions& options);

}  // namespace mpcal::experiments
