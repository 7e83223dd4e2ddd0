// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Closing the loop of a log calibration with the simulator: the monte_carlo study of
// this very calibration (design.yaml + positions.csv: the fitted directions as
// positions with each interval's sample count, the measured white noise, the fitted
// parameters as the truth), its Monte Carlo, and the bound of other procedures at
// the same truth and noise.

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/config/study_config.h"

namespace mpcal::experiments {

// The study of one calibration, made in code: its positions (the fitted directions,
// each with its interval's sample count, named by `positions_csv`, the file that
// CalibrationPositionsCsv's text is for, as design.yaml names it: relative to
// design.yaml's folder), the white noise measured in the intervals
// (and with the full weight the random walk, the mean gap between the intervals as
// transition_s), the fitted parameters as the truth. Validated; its positions carry
// the digest of positions.csv as CalibrationPositionsCsv writes it with `made_by`.
StudyConfig CalibrationStudy(const CalibrationResult& result, double sample_rate_hz,
                             const std::filesystem::path& positions_csv, int trials,
                             const std::string& made_by);
// positions.csv's text: the study's positions with each interval's count.
std::string CalibrationPositionsCsv(const StudyConfig& study, const std::string& made_by);
// design.yaml's text: the study, as a person reads and `mpcal run` reads it.
std::string CalibrationDesignYaml(const StudyConfig& study, const std::string& made_by);

// Runs the study (written to `design_yaml`, which its manifest names) into out_dir
// (threads workers) and returns the RMS of each parameter [SI] and its trial count;
// its report says `made_by` (the calibrate command) made it; `stop` (when given)
// ends it early, as it ends a run.
CalibrationPrediction PredictCalibration(const StudyConfig& study,
                                         const std::filesystem::path& design_yaml,
                                         const std::filesystem::path& out_dir,
                                         int threads, const std::string& made_by,
                                         const std::atomic<bool>* stop = nullptr);

// The bound at the fitted truth and noise of: cube26 at the same total samples, the
// same positions with twice the dwell, and (norm methods) the best design of the
// same count found by the design search at the same total time.
std::vector<ProcedureBound> AlternativeProcedures(const CalibrationResult& result);

}  // namespace mpcal::experiments
