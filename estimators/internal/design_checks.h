// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The preconditions of a Design (bound/crlb.h) and the variance of its position
// means, shared by the bounds of bound/.

#include <cstddef>

#include "estimators/bound/crlb.h"

namespace mpcal::estimators {

// Throws std::invalid_argument naming the field and value for a design that breaks
// the preconditions of crlb.h.
void ValidateDesign(const Design& design);

// Variance of each axis of the mean of position i: s_i^2 = sigma^2 / N_i (law of
// the mean).
double MeanVariance(const Design& design, std::size_t i);

}  // namespace mpcal::estimators
