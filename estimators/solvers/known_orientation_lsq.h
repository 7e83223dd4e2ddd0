// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MSPM, the modified six-position method: known directions, linear least squares.

#include <span>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"

namespace mpcal::estimators {

// All nine parameters by weighted linear least squares on l = T (K d) + b with the
// known directions d. Status kSingularDesign when the directions do not determine
// them (e.g. all in one plane). `covariance`: N^-1 whole or its diagonal only.
Estimate SolveKnownOrientationLsq(std::span<const StaticObservation> observations,
                                  double K,
                                  CovarianceOutput covariance = CovarianceOutput::kFull);

// MSPM with the mounting rotation phi of the sensor in its fixture (M1)
// (mounting_rotation.h), the directions d in the fixture's frame: the general matrix
// A = T R^T and b by weighted linear least squares, l_i = A (K d_i) + b, row by row
// on the regressors [K d_i; 1] (every axis of a position has the same weight, so the
// three rows share one 4 x 4 normal matrix), then A split into T and R
// (SplitMountedMatrix). (xi, phi) is a reparameterisation of (A, b), so the split of
// the least-squares (A, b) is the least-squares (xi, phi) of (M1) itself (the
// invariance of maximum likelihood [Kay1993, Sec. 7.6]); its covariance is the
// inverse of the information sum J_i^T J_i / v_i at the solution, J_i =
// MountedForwardJacobian (3 x 12). Status kSingularDesign when the directions do not
// determine A and b (the points K d_i in one plane, e.g. a circle of latitude, or
// fewer than four), kInvalidInput when A reads an axis flipped (det A <= 0).
Estimate SolveMountedKnownOrientationLsq(std::span<const StaticObservation> observations,
                                         double K);

}  // namespace mpcal::estimators
