// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal crlb`: the Cramér–Rao bound and the design scores of a study's design point,
// without simulation.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

// The rows of crlb.csv: every sensor's bound at the study's design point.
std::vector<CrlbRow> StudyCrlbRows(const StudyConfig& config);

// Writes crlb.csv, criteria.csv and positions.csv (the mounts in the order visited,
// in the format `positions:` reads) to out_dir (nothing when it is empty) and returns
// the table `mpcal crlb` prints.
std::string WriteStudyBound(const StudyConfig& config,
                            const std::filesystem::path& out_dir);

}  // namespace mpcal::experiments
