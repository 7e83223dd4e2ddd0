// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal crlb`: the Cramér–Rao bound and the design scores of a study, without
// simulation, at every design point `mpcal run` would run (run_study.h StudyPoints):
// the one point of monte_carlo, every N of a sample_size_sweep, every set of
// position_sets, every value (and method) of a parameter_sweep.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/output/crlb_table.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

// The rows of crlb.csv of one design point: every sensor's bound at `config`'s.
std::vector<CrlbRow> StudyCrlbRows(const StudyConfig& config);
// The same rows with every sensor's estimator's own spread in place of the bound
// (SensorEstimatorBounds: SPM's exact covariance, the others' bound).
std::vector<CrlbRow> StudyEstimatorRows(const StudyConfig& config);

// The bound and the scores at every point of the study, in the order its run visits
// them, each led by the point's cells (none for monte_carlo).
std::vector<BoundTable> StudyPointBounds(const StudyConfig& config);

// crlb.csv of every point: the study's leading columns (what its summary.csv begins
// with: StudyLeadingNames), then the columns of one point's.
std::string StudyCrlbCsv(const StudyConfig& config);

// The files WriteStudyBound writes: crlb.csv, criteria.csv and positions.csv, and
// directions.csv when the points visit different positions.
std::vector<std::string> StudyBoundFiles(const StudyConfig& config);

// Writes StudyBoundFiles to out_dir (nothing when it is empty) and returns the table
// `mpcal crlb` prints: crlb.csv and criteria.csv with the points' leading columns;
// positions.csv the design point's mounts in the order visited, in the format
// `positions:` reads; directions.csv every point's directions, led by its cells.
std::string WriteStudyBound(const StudyConfig& config,
                            const std::filesystem::path& out_dir);

}  // namespace mpcal::experiments
