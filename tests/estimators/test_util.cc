// SPDX-License-Identifier: BSD-3-Clause
#include "tests/estimators/test_util.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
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

namespace {
bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
}  // namespace

void ExpectVariancesOnlyAsFull(const Estimate& full, const Estimate& variances,
                               const std::string& what) {
  EXPECT_EQ(variances.status, full.status) << what;
  EXPECT_EQ(variances.iterations, full.iterations) << what;
  EXPECT_EQ(variances.message, full.message) << what;
  EXPECT_TRUE(SameBits(variances.final_correction, full.final_correction)) << what;
  for (int i = 0; i < kNumParams; ++i) {
    EXPECT_TRUE(SameBits(variances.xi[i], full.xi[i])) << what << ' ' << ParamName(i);
    for (int j = 0; j < kNumParams; ++j) {
      const double expected = i == j ? full.covariance(i, i) : 0.0;
      EXPECT_TRUE(SameBits(variances.covariance(i, j), expected))
          << what << " covariance (" << i << ", " << j << ")";
    }
  }
}

}  // namespace mpcal::estimators::testing
