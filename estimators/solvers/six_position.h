// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// SPM, the six-position method [Paper; Syed2007].

#include <span>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"

namespace mpcal::estimators {

// b_i = (l_i+ + l_i-)/2, SF_i = (l_i+ - l_i-)/(2K) - 1, from the observations whose
// known direction is +-e_i (within kUnitVectorTolerance, unit_vector.h), l_i+- the
// inverse-variance weighted mean of axis i's readings over all of them (one each in
// the six-position set; two where a turntable turns both ways); th is not
// estimated, the other positions are not used. Needs every observation's direction.
Estimate SolveSixPosition(std::span<const StaticObservation> observations, double K);

}  // namespace mpcal::estimators
