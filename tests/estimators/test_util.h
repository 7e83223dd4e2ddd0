// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Checks shared by the estimator tests: every documented precondition fails with a
// clear message; a fit of the variances only is the full fit.

#include <functional>
#include <string>

#include "estimators/model/estimate.h"

namespace mpcal::estimators::testing {

// Expects `call` to throw std::invalid_argument whose message names `field`; adds a
// failure if it returns instead. Any other exception escapes to the test.
void ExpectInvalidArgument(const std::function<void()>& call, const std::string& field);

// A fit asked for variances only (CovarianceOutput::kVariances) is the full fit but
// for the covariance's off-diagonal entries, which are 0: the same parameters,
// status, iterations, message, last step and variances, to the bit.
void ExpectVariancesOnlyAsFull(const Estimate& full, const Estimate& variances,
                               const std::string& what);

}  // namespace mpcal::estimators::testing
