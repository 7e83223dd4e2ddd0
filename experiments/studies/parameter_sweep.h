// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The parameter_sweep study: the monte_carlo study at every value of one study key
// (or of several keys set together, e.g. the pose error of both sensors), optionally
// with several methods at each value. The methods of a value share its seed, so they
// calibrate the same data; the values have seeds of their own (PointSeed). Every
// point is validated before the first trial (ParameterSweepPoints).
//
// The bound in every row is the white-noise bound of the ideal rig: what a swept
// rig error or noise process costs shows as RMS / CRLB above 1.
//
// Outputs: summary.csv and trials.csv with leading columns <key> and (with
// sweep.methods) method, report.md, manifest.json.

#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// A point per value (and method), in the sweep's order.
std::vector<StudyPoint> ParameterSweepStudyPoints(const StudyConfig& config);
// The leading columns of its tables: the swept keys' column (SweepColumn) and, with
// sweep.methods, method.
std::vector<std::string> ParameterSweepLeadingNames(const StudyConfig& config);
StudyRun RunParameterSweep(const StudyConfig& config, const RunStudyOptions& options);

}  // namespace mpcal::experiments
