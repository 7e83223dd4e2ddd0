// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MPM / MMPM: the Gauss-Helmert (implicit) least squares of [Paper, Eqs. (7)-(10)] on
// the norm condition (5); gauss_helmert.cc gives the iteration.

#include <optional>
#include <span>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"
#include "estimators/model/position_covariance.h"

namespace mpcal::estimators {

struct GaussHelmertOptions {
  int max_iterations = 30;  // >= 1
  // Converged when the scaled step s_k = max_j |Delta_j| / scale_j, or the error left
  // after it as estimated from the last two steps, s_k^2 / (s_{k-1} - s_k) (linear
  // convergence, gauss_helmert.cc), is <= step_tolerance (finite, > 0), with
  // scale_j = 1 for SF and th (dimensionless / rad) and K for the biases, and the
  // solution determines every SF and th: 5 sd_j <= max_abs_scale_or_angle, sd_j from
  // the fit's covariance; otherwise the fit is kSingularDesign.
  double step_tolerance = 1e-10;
  // Diverged when |SF_j| or |th_j| exceeds this (finite, > 0; the model is for small
  // errors) or an iterate leaves the model's domain (CalibrationModel::Admits).
  double max_abs_scale_or_angle = 0.5;
  CovarianceOutput covariance = CovarianceOutput::kFull;
};

// Throws std::invalid_argument "GaussHelmertOptions.<field> = <value> must be ..."
// unless every field satisfies its constraint above.
void ValidateGaussHelmertOptions(const GaussHelmertOptions& options);

// The fewest positions the norm fit takes: one more than its parameters, for the
// redundancy its variance factor (sigma0) needs.
inline constexpr int kNormFitMinPositions = kNumParams + 1;

// The iteration of [Paper, Eqs. (7)-(10)] on the norm condition (5), from the SPM
// formulas on the faces found by their readings with the angles from the faces'
// cross-axis readings (or from a sphere fit without the faces). Directions are
// not used. Needs kNormFitMinPositions. Throws std::invalid_argument for
// invalid options; a fit that fails is an Estimate with its status, the parameters
// it estimates and its last iterate.
Estimate SolveGaussHelmertNorm(std::span<const StaticObservation> observations, double K,
                               const GaussHelmertOptions& options = {});

// The same iteration with the full weight: the means' covariance I_3 (x) C in
// place of the paper's diagonal G^-1 = diag(sigma_i^2 / N_i) I_3
// (correlated_norm_positions.h gives the equations); the observations' sigma and
// counts are checked as for the diagonal fit, but not used. The estimate's covariance is
// (A^T M^-1 A)^-1 in the units of C. With C = diag(sigma_i^2 / N_i) it is the diagonal
// fit up to rounding. Throws std::invalid_argument when C does not have one position per
// observation.
Estimate SolveGaussHelmertNorm(std::span<const StaticObservation> observations, double K,
                               const PositionCovariance& covariance,
                               const GaussHelmertOptions& options = {});

// The a-posteriori variance factor of a full-weight fit, to first order:
//   sigma0^2 = w^T M^-1 w / (n - 9),  w_i = F(l_i, xi)  (5),  M = B (I_3 (x) C) B^T
// at the estimate xi, with the readings themselves (the adjusted observations differ
// from them by the noise: the difference is of second order in w). Empty for n <= 9
// (no redundancy) or a degenerate M. Throws std::invalid_argument when C does not
// have one position per observation.
std::optional<double> FullWeightVarianceFactor(
    std::span<const StaticObservation> observations, double K,
    const PositionCovariance& covariance, const ParamVector& xi);

}  // namespace mpcal::estimators
