#pragma once
// The four calibration methods of [Paper] and the solver each uses.

#include <span>
#include <string_view>

#include "estimators/estimate.h"
#include "estimators/observation.h"

namespace mpcal::estimators {

enum class Method {
  kSixPosition,          // SPM: closed form from the six +-axis positions
  kKnownOrientationLsq,  // MSPM: linear least squares, known directions
  kNorm,                 // MPM / MMPM: Gauss-Helmert on the norm condition
};

// "spm", "mspm", "mpm" (the norm method; MMPM is the same solver with K = rate).
std::string_view MethodName(Method method);

struct GaussHelmertOptions {
  int max_iterations = 30;
  // Converged when max_j |Delta_j| / scale_j <= step_tolerance, with scale_j = 1 for
  // SF and th (dimensionless / rad) and K for the biases (sensor units).
  double step_tolerance = 1e-10;
  // Diverged when |SF_j| or |th_j| exceeds this (the model is for small errors).
  double max_abs_scale_or_angle = 0.5;
};

// SPM [Paper; Syed2007]: b_i = (l_i+ + l_i-)/2, SF_i = (l_i+ - l_i-)/(2K) - 1, from
// the observations whose known direction is +-e_i (within 1e-6), l_i+- the
// inverse-variance weighted mean of axis i's readings over all of them (one each in
// the six-position set; two where a turntable turns both ways); th is not
// estimated, the other positions are not used. Needs every observation's direction.
Estimate SolveSixPosition(std::span<const StaticObservation> observations, double K);

// MSPM: all nine parameters by weighted linear least squares on l = T (K d) + b with
// the known directions d. Status kSingularDesign when the directions do not
// determine them (e.g. all in one plane).
Estimate SolveKnownOrientationLsq(std::span<const StaticObservation> observations,
                                  double K);

// MPM / MMPM: the Gauss-Helmert iteration of [Paper, Eqs. (7)-(10)] on the norm
// condition (5). Directions are not used. Needs more positions than parameters.
Estimate SolveGaussHelmertNorm(std::span<const StaticObservation> observations, double K,
                               const GaussHelmertOptions& options = {});

// Dispatches to the solver of `method`.
Estimate Calibrate(Method method, std::span<const StaticObservation> observations,
                   double K, const GaussHelmertOptions& options = {});

}  // namespace mpcal::estimators
