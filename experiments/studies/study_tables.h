// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Tables a run writes beside summary.csv, from its points, for what summary.csv's
// rows (one per sensor x parameter x axis) cannot hold:
//
//   yield.csv           each sensor with a `spec`: the share of its trials with every
//                       limited parameter within its limit (a failed fit is out), and
//                       its exact 95 % interval (the "all limited" line of report.md)
//   rig_prediction.csv  each gyroscope on a table with a rate error or an Earth rate:
//                       the first-order mean error of its scale factors
//                       (sim/rig_first_order.h), the line its Monte Carlo mean sits on
//
// Each with the leading columns of the study's summary.csv (its points' labels), for
// the points summary.csv reports.

#include <span>
#include <string>

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// Writes each table (yield.csv when a sensor of a point has a spec,
// rig_prediction.csv when a point's rig shifts a scale factor) as a file of the run
// (WriteRunFile).
void WriteStudyTables(StudyRun& run, std::span<const std::string> leading_names,
                      bool include_partial, const RunStudyOptions& options);

}  // namespace mpcal::experiments
