// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Checks shared by the estimator tests (the precondition tests: every documented
// precondition fails with a clear message).

#include <functional>
#include <string>

namespace mpcal::estimators::testing {

// Expects `call` to throw std::invalid_argument whose message names `field`; adds a
// failure if it returns instead. Any other exception escapes to the test.
void ExpectInvalidArgument(const std::function<void()>& call, const std::string& field);

}  // namespace mpcal::estimators::testing
