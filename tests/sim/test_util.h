// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Helpers shared by the sim tests, which are written inside mpcal::sim::testing to
// name them directly.

#include <functional>
#include <string>

namespace mpcal::sim::testing {

// The message of the std::invalid_argument that `f` throws (empty if none), for
// the precondition tests that check what the message names. Any other exception
// escapes to the test.
std::string InvalidArgumentMessage(const std::function<void()>& f);

}  // namespace mpcal::sim::testing
