// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal fit-table`: which per-sample noise and turntable rate explain a published
// table of relative RMS errors, if the published errors sit at the Cramér–Rao bound
// of the study's design (positions, samples per position, true values, method).
//
// Model of cell c (sensor s, parameter j), with r_c the published relative RMS [%]:
//   log r_c = log(100 CRLB_j(sigma_s, K_s) / |xi_j|) + rho_c
// fitted by least squares (estimators/solvers/nonlinear_least_squares.h, which reports
// its status: a fit that does not converge is an error) over theta = (log sigma_acc, log
// sigma_gyro, log K_gyro) (each only when the table can determine it). The covariance of
// theta is s^2 (J^T J)^-1 with s^2 = RSS / (n - p), intervals with Student's t.
//
// Consistency with the design: each (sensor, parameter) group of axes gets a free
// offset; F = ((RSS - RSS_g) / (G - p)) / (RSS_g / (n - G)) against F(G-p, n-G). A
// small p says the ratios between the groups are not those the design predicts.
//
// Implied trials M: were each cell a Monte Carlo estimate over M trials, log r_c
// would scatter with variance 1/(2M) (var(RMS^2)/RMS^4 = 2/M for normal errors)
// plus the printed rounding, (0.1 / r_c)^2 / 12 for one decimal. M solves
// sum_c (within-group residual)^2 / var_c(M) = n - G, and its 95 % interval is where
// that sum lies between the chi-square(n - G) 2.5 % and 97.5 % quantiles.

#include <filesystem>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"

namespace mpcal::experiments {

struct FitTableArgs {
  std::filesystem::path table_csv;
  std::filesystem::path out_dir;
};

// Fits, writes fit.json and fit_overrides.txt (one --set key=value per line; the
// white noise under the key the study file uses, sigma or density) to out_dir (nothing
// when it is empty), and returns a printable summary. Throws ConfigError for a bad
// table.
std::string RunFitTable(const StudyConfig& config, const FitTableArgs& args);

}  // namespace mpcal::experiments
