// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// report.md: the human-readable tables of a study.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/output/point_cells.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

// "Made by `<command line>` (mpcal <version>)." for a report's head: no revision or
// time, so that a report regenerates to the same bytes (run.json records the build).
std::string MadeBy(std::string_view command_line);

struct ReportContext {
  std::string title;
  std::string how_made;  // the command and build, one line
  std::int64_t trials_requested = 0;
  std::int64_t trials_done = 0;
  bool interrupted = false;
  std::string write_failure;  // why a failed write stopped the run, if one did
};

// The Monte Carlo report: per sensor, each parameter's relative RMS with its CI,
// the relative CRLB and their ratio; fit failures by status.
std::string RenderMonteCarloReport(const ReportContext& context,
                                   const StudyConfig& config,
                                   const std::vector<SummaryRow>& rows,
                                   const std::vector<SensorAccumulator>& accumulators);

// The largest RMS / CRLB over a sensor's observable parameters, if any.
std::optional<double> WorstRmsToCrlb(const std::vector<SummaryRow>& rows,
                                     std::string_view sensor);
// A ratio as the reports print it: 3 decimals, "–" when absent.
std::string FormatRatio(const std::optional<double>& ratio);
// A sensor's failed fits (every row of a sensor holds the same count).
std::int64_t FailedFits(const std::vector<SummaryRow>& rows, std::string_view sensor);

// A value a person reads in a table (number_format.h's rule), "–" when absent.
std::string ReadableCell(const std::optional<double>& value);
// "4100 samples per position", or, for a positions file with its own counts,
// "19200 samples in all (each position's own count, from the file)".
std::string SampleCountText(const StudyConfig& config);

}  // namespace mpcal::experiments
