// SPDX-License-Identifier: BSD-3-Clause
#include "tests/sim/test_util.h"

#include <stdexcept>

namespace mpcal::sim::testing {

std::string InvalidArgumentMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace mpcal::sim::testing
