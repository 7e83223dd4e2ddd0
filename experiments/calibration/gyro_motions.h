// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the gyroscope's calibration does over each motion: how far the integrated
// rotation misses carrying gravity's direction at rest k onto the one at rest k+1,
// at the fitted model, against that residual's own a-priori noise
// (estimators/gyro/gyro_integration.h, (RES)):
//
//   misfit_k = |r_k|           the angle by which R(Q_k)^T u_k misses u_k+1 [rad],
//                              to first order
//   chi2_k   = r_k^T C_k^-1 r_k,  C_k the residual's 2 x 2 a-priori covariance
//   p_k      = exp(-chi2_k / 2)   P(chi-square_2 > chi2_k): the chance of a misfit
//                                 as large from the noise alone
//
// The twelve fitted parameters take up 12 of the fit's degrees of freedom, so the
// chi2 sum a little below 2 per motion on average; a motion far above it carries
// what the model does not: a clipped rate, a bump, a stream offset, a pose that
// moved. A motion left out (gyro_saturation.h) has no residual.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "estimators/gyro/gyro_integration.h"

namespace mpcal::experiments {

inline constexpr double kMisfitP = 1e-3;  // a motion beyond the noise: p_k below it

struct GyroMotionCheck {
  double start_s = 0.0, end_s = 0.0;
  int samples = 0;
  double peak_rate_radps = 0.0;  // max |w_a| of its corrected samples
  bool left_out = false;
  double misfit_rad = 0.0;  // |r_k|
  double sd_rad = 0.0;      // sqrt(trace C_k / 2), the misfit's noise per component
  double chi2 = 0.0;
  double p_value = 1.0;
};

// One row per motion of `data`, at the fitted xi and headings (with a latitude);
// `options` as the fit's.
std::vector<GyroMotionCheck> CheckGyroMotions(
    const estimators::IntegrationData& data, const estimators::CalibrationModel& accel,
    double gravity, const estimators::GyroParamVector& xi,
    const estimators::IntegrationOptions& options,
    const std::vector<double>& headings_rad = {});

// The motions whose misfit is beyond what the noise gives at p < 0.001, worst
// first, as one note ("" when none): where a large sigma0 comes from.
std::string MisfitMotionsNote(const std::vector<GyroMotionCheck>& motions);

// motions.csv: motion, start_s, end_s, samples, peak_rate_dps, left_out, misfit_deg,
// sd_deg, chi2, p_value.
std::string GyroMotionsCsv(const std::vector<GyroMotionCheck>& motions);

}  // namespace mpcal::experiments
