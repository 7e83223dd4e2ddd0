// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal crlb`: the Cramér–Rao bound and the design scores of a study's design point,
// without simulation.

#include <filesystem>
#include <string>

#include "experiments/config/study_config.h"

namespace mpcal::experiments {

// Writes crlb.csv, criteria.csv and positions.csv (the mounts in the order visited,
// in the format `positions:` reads) to out_dir (nothing when it is empty) and returns
// the table `mpcal crlb` prints.
std::string WriteStudyBound(const StudyConfig& config,
                            const std::filesystem::path& out_dir);

}  // namespace mpcal::experiments
