// SPDX-License-Identifier: BSD-3-Clause
// Numbers in messages (number_text.h).
#include "estimators/base/number_text.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace mpcal::estimators::testing {
namespace {

TEST(NumberTextTest, ShortestRoundTrip) {
  EXPECT_EQ(NumberText(0.05), "0.05");
  EXPECT_EQ(NumberText(1e-9), "1e-09");
  EXPECT_EQ(NumberText(-3.0), "-3");
  EXPECT_EQ(NumberText(5e-324), "5e-324");
  EXPECT_EQ(NumberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(NumberText(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(NumberText(std::numeric_limits<double>::quiet_NaN()), "nan");
  for (const double x : {0.1, 1.0 / 3.0, 6.02214076e23, -2.2250738585072014e-308}) {
    EXPECT_EQ(std::stod(NumberText(x)), x) << NumberText(x);
  }
  EXPECT_EQ(VectorText(Eigen::Vector3d(1, -0.5, 0)), "(1, -0.5, 0)");
}

// Every digit that tells the value apart, where six significant digits (the default
// of a stream) would not: 0.0047123456789 is not 0.00471235.
TEST(NumberTextTest, KeepsEveryDigitAndTheSignOfZero) {
  EXPECT_EQ(NumberText(0.0047123456789), "0.0047123456789");
  EXPECT_EQ(NumberText(9.806650001), "9.806650001");
  EXPECT_EQ(NumberText(-0.0), "-0");
  EXPECT_EQ(NumberText(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(VectorText(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 1e300,
                                       -std::numeric_limits<double>::infinity())),
            "(nan, 1e+300, -inf)");
}

}  // namespace
}  // namespace mpcal::estimators::testing
