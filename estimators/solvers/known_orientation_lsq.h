// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MSPM, the modified six-position method: known directions, linear least squares.

#include <span>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"

namespace mpcal::estimators {

// All nine parameters by weighted linear least squares on l = T (K d) + b with the
// known directions d. Status kSingularDesign when the directions do not determine
// them (e.g. all in one plane).
Estimate SolveKnownOrientationLsq(std::span<const StaticObservation> observations,
                                  double K);

}  // namespace mpcal::estimators
