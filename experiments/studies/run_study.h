// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal run`: a study of any kind, by its kind (the variant of StudyConfig).

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// The design points of a study of any kind, as its run makes them.
std::vector<StudyPoint> StudyPoints(const StudyConfig& config);
// The names of the leading columns of its tables, one per cell of a point (none for
// monte_carlo): what summary.csv and crlb.csv begin with.
std::vector<std::string> StudyLeadingNames(const StudyConfig& config);

// Into options.out_dir, locked for the run; or, without one, in memory (the run's
// files only in StudyRun::files). When a write failed mid-run (a full disk), the
// outputs that fit are written for the trials done, and then it throws
// std::runtime_error with the system's reason and whether --resume can continue.
StudyRun RunStudy(const StudyConfig& config, const RunStudyOptions& options);

}  // namespace mpcal::experiments
