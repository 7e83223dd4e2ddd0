// SPDX-License-Identifier: BSD-3-Clause
#include "tests/estimators/test_util.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace mpcal::estimators::testing {

void ExpectInvalidArgument(const std::function<void()>& call, const std::string& field) {
  try {
    call();
    ADD_FAILURE() << "no exception for a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

}  // namespace mpcal::estimators::testing
