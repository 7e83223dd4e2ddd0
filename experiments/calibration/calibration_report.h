// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The readable side of a log calibration: intervals.csv (every interval found, used
// or not and why, with its standardised residual), norm.csv (the norm of the reading
// over time, for the picture) and report.md (the parameters with both standard
// deviations, the detection, the fit's residuals, what the Monte Carlo of this
// calibration predicts, and what more positions or a longer dwell would buy).
// scripts/plot_calibration.py draws the two pictures from the CSVs.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/calibration/calibration_file.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/calibration/log_calibration.h"

namespace mpcal::experiments {

// intervals.csv, means and stds in the log's units; start_s and end_s (the times of
// the interval's first and last samples) as the shortest text that reads back as the
// same double, so that `calibrate --intervals intervals.csv` selects the same samples
// again (nine digits would move a time by up to 5e-9 relative: off the first sample of
// the log, or past a sample at either end).
std::string IntervalsCsv(const CalibrationResult& result, const LogScale& scale);

// norm.csv: t_s, the calibrated reading x = T^-1 (l - b) [SI] and its norm (K in
// every static interval, by the fit), and whether the sample lies in a used
// interval; at most max_rows rows (every k-th sample).
std::string NormCsv(std::span<const double> t, std::span<const Eigen::Vector3d> readings,
                    const CalibrationResult& result, const LogScale& scale,
                    std::size_t max_rows = 20000);

// The spread the Monte Carlo of this calibration's design (design.yaml) gives, in
// the file's units, for each parameter; empty cells where it has none.
struct CalibrationPrediction {
  std::int64_t trials = 0;  // done
  std::int64_t of = 0;      // asked for (the study's)
  estimators::ParamVector rms = estimators::ParamVector::Zero();
  std::string study_dir;
  // An IMU's: the gyroscope's twelve by integration on the log's motion [SI].
  std::optional<estimators::GyroParamVector> gyroscope_rms = std::nullopt;
};

// The bound of another procedure at the same truth and noise: a label ("cube26 at
// the same total time") and the standard deviation of each parameter [SI].
struct ProcedureBound {
  std::string label;
  estimators::ParamVector std = estimators::ParamVector::Zero();
};

std::string CalibrationReport(const CalibrationResult& result,
                              const CalibrationProvenance& provenance,
                              const std::optional<CalibrationPrediction>& prediction,
                              const std::vector<ProcedureBound>& alternatives);

// The gyroscope's section of an IMU's report.md: its twelve parameters in the
// file's units (bias in log units, angles in degrees) with both deviations, the
// fit's sigma0 and where the bias came from.
// With a prediction that has the gyroscope's rows, its RMS column beside them and
// what the prediction assumed.
std::string GyroscopeReportSection(
    const GyroCalibrationResult& gyroscope,
    const std::optional<CalibrationPrediction>& prediction = std::nullopt);

}  // namespace mpcal::experiments
