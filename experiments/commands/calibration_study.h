#pragma once
// Closing the loop of a log calibration with the simulator: the monte_carlo study of
// this very calibration (design.yaml + positions.csv: the fitted directions as
// positions with each interval's sample count, the measured white noise, the fitted
// parameters as the truth), its Monte Carlo, and the bound of other procedures at
// the same truth and noise.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_report.h"
#include "experiments/calibration/log_calibration.h"

namespace mpcal::experiments {

// design.yaml's text; its positions are read from `positions_csv` (the path as a
// study file names it, relative to the folder mpcal runs in).
std::string CalibrationDesignYaml(const CalibrationResult& result,
                                  const std::string& name, double sample_rate_hz,
                                  const std::filesystem::path& positions_csv, int trials,
                                  const std::string& made_by);
// positions.csv: the design's directions with each interval's count.
std::string CalibrationPositionsCsv(const CalibrationResult& result,
                                    const std::string& made_by);

// Runs design.yaml's study into out_dir (threads workers) and returns the RMS of
// each parameter [SI] and its trial count.
CalibrationPrediction PredictCalibration(const std::filesystem::path& design_yaml,
                                         const std::filesystem::path& out_dir,
                                         int threads);

// The bound at the fitted truth and noise of: cube26 at the same total samples, the
// same positions with twice the dwell, and (norm methods) the best design of the
// same count found by the design search at the same total time.
std::vector<ProcedureBound> AlternativeProcedures(const CalibrationResult& result);

}  // namespace mpcal::experiments
