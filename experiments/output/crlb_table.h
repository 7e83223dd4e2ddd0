// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What `mpcal crlb` prints: the bound alone and the design's scores, as aligned
// columns, at one design point or at every point of a study of several.

#include <span>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

// One design point's bound as `mpcal crlb` prints it: the point's leading cells (none
// for monte_carlo), its rows and its design scores.
struct BoundTable {
  std::vector<std::string> cells;
  std::vector<CrlbRow> rows;
  std::vector<CriteriaRow> criteria;
};
// The bound alone and the design's scores, as `mpcal crlb` prints them: one table of
// every point, each row led by its point's cells under leading_names.
std::string RenderCrlbTable(const StudyConfig& config,
                            std::span<const std::string> leading_names,
                            std::span<const BoundTable> points);

}  // namespace mpcal::experiments
