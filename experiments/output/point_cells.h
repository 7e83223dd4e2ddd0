// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Cells of a multi-point report (sample_size_sweep, position_sets, parameter_sweep):
// a point's key parameters (SF_x, b_x, θ_zx) relative and absolute, and a sensor's
// yield against its spec.

#include <string>
#include <string_view>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/engine/accumulator.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

// " | SF_x | b_x | θ_zx" for one sensor's rows, each "relative RMS (relative CRLB)",
// %.
std::string KeyParameterCells(const std::vector<SummaryRow>& rows,
                              std::string_view sensor);

// The same parameters absolute, in each one's display unit: the header cells
// " | SF_x | b_x, mg | θ_zx, deg" (a scale factor has no unit) and a point's cells,
// each "RMS (CRLB)".
std::string KeyParameterAbsoluteHeader(const std::vector<SummaryRow>& rows,
                                       std::string_view sensor);
std::string KeyParameterAbsoluteCells(const std::vector<SummaryRow>& rows,
                                      std::string_view sensor);

// The share of a sensor's trials with every limited parameter within its spec (a
// failed fit is out) and its exact 95 % interval [ClopperPearson1934], "98.2 (97.7 –
// 98.6)" in %, as yield.csv gives it; "–" without a spec or a trial.
std::string JointYieldCell(const SensorStudyConfig& sensor,
                           const SensorAccumulator& accumulator);

}  // namespace mpcal::experiments
