#pragma once
// report.md: the human-readable tables of a study.

#include <string>
#include <vector>

#include "experiments/summary.h"

namespace mpcal::experiments {

struct ReportContext {
  std::string title;
  std::string how_made;  // the command and build, one line
  std::int64_t trials_requested = 0;
  std::int64_t trials_done = 0;
  bool interrupted = false;
};

// The Monte Carlo report: per sensor, each parameter's relative RMS with its CI,
// the relative CRLB and their ratio; fit failures by status.
std::string RenderMonteCarloReport(const ReportContext& context,
                                   const StudyConfig& config,
                                   const std::vector<SummaryRow>& rows,
                                   const std::vector<SensorAccumulator>& accumulators);

// The bound alone, as `mpcal crlb` prints it.
std::string RenderCrlbTable(const StudyConfig& config, const std::vector<CrlbRow>& rows);

}  // namespace mpcal::experiments
