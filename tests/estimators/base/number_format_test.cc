// SPDX-License-Identifier: BSD-3-Clause
// Numbers people read (ReadableNumber: four significant digits, a value beside its
// sigma to the sigma's second digit), rates rounded to what timestamps resolve, and
// the text cells of CSV files: quoted only when a comma, quote or line end would
// otherwise break the row into other columns.
#include "estimators/base/number_format.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace mpcal {
namespace {

// The CSV files' nine digits were written by printf's %.9g; every committed CSV stays
// the same bytes only if FormatNumber is that format exactly: random bit patterns (all
// exponents, subnormals included) and the values at the edges of its notation.
TEST(FormatNumber, IsPrintfsNineSignificantDigits) {
  std::mt19937_64 bits(20261225);
  std::vector<double> values = {
      0.0, -0.0,        1e-5,   9.99999999e-5,          1e-4, 123456789.0,
      1e9, 999999999.5, 5e-324, 1.7976931348623157e308, 0.1,  -2.5};
  for (int k = 0; k < 200000; ++k) {
    const double v = std::bit_cast<double>(bits());
    if (std::isfinite(v)) values.push_back(v);
  }
  for (const double v : values) {
    char expected[32];
    std::snprintf(expected, sizeof expected, "%.9g", v);
    ASSERT_EQ(FormatNumber(v), std::string(expected))
        << "bits " << std::bit_cast<std::uint64_t>(v);
  }
  EXPECT_EQ(FormatNumber(std::nullopt), "");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "");
}

TEST(ReadableNumber, FourSignificantDigitsWithoutFloatNoise) {
  EXPECT_EQ(ReadableNumber(0.7800000000000011), "0.78");
  EXPECT_EQ(ReadableNumber(100.00000000009095), "100");
  EXPECT_EQ(ReadableNumber(8173.87), "8174");
  EXPECT_EQ(ReadableNumber(0.0047123456789), "0.004712");
  EXPECT_EQ(ReadableNumber(-2.5), "-2.5");
  EXPECT_EQ(ReadableNumber(0.99996), "1");
}

TEST(ReadableNumber, TheIntegerPartIsNeverCut) {
  EXPECT_EQ(ReadableNumber(32768.4), "32768");
  EXPECT_EQ(ReadableNumber(-123456.7), "-123457");
  EXPECT_EQ(ReadableNumber(999999.4), "999999");
  EXPECT_EQ(ReadableNumber(9.99996), "10");
}

TEST(ReadableNumber, NoNegativeZeroAndExponentsAtTheEnds) {
  EXPECT_EQ(ReadableNumber(-0.0), "0");
  EXPECT_EQ(ReadableNumber(0.0), "0");
  EXPECT_EQ(ReadableNumber(1e-9), "1e-09");
  EXPECT_EQ(ReadableNumber(-3.14159e-5), "-3.142e-05");
  EXPECT_EQ(ReadableNumber(1234567.0), "1.235e+06");
  EXPECT_EQ(ReadableNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(ReadableNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(ReadableNumber, AValueBesideItsSigmaKeepsTheSigmasSecondDigit) {
  EXPECT_EQ(ReadableNumber(32803.4213, 0.2031), "32803.42");
  EXPECT_EQ(ReadableNumber(0.2031, 0.2031), "0.20");
  EXPECT_EQ(ReadableNumber(0.0039951, 9.6e-5), "0.003995");
  EXPECT_EQ(ReadableNumber(-0.0000001, 0.02), "0.000");
  EXPECT_EQ(ReadableNumber(123456.0, 2345.0), "123500");
  EXPECT_EQ(ReadableNumber(8173.87, 0.0), "8174");  // no sigma: the four digits
}

TEST(RoundedToSignificant, TheNearestDecimal) {
  EXPECT_EQ(RoundedToSignificant(100.00000000009095, 8), 100.0);
  EXPECT_EQ(RoundedToSignificant(101.01010101, 3), 101.0);
  EXPECT_EQ(RoundedToSignificant(-0.000123456, 2), -0.00012);
  EXPECT_EQ(RoundedToSignificant(0.0, 3), 0.0);
}

TEST(DecimalResolution, TheStepTheTextCarried) {
  const std::vector<double> four = {12.3456, 12.3556, 1000.0001, 0.01};
  EXPECT_EQ(DecimalResolution(four, 9), 1e-4);
  const std::vector<double> whole = {1.0, 2.0, 40.0};
  EXPECT_EQ(DecimalResolution(whole, 9), 1.0);
  const std::vector<double> jittered = {0.1 / 3.0, 0.2 / 3.0};
  EXPECT_EQ(DecimalResolution(jittered, 9), 1e-9);
}

TEST(CsvText, PlainTextStaysAsItIs) {
  EXPECT_EQ(CsvText(""), "");
  EXPECT_EQ(CsvText("too short; 12 samples"), "too short; 12 samples");
}

TEST(CsvText, ACommaAQuoteOrALineEndIsQuotedWithQuotesDoubled) {
  EXPECT_EQ(CsvText("frozen: every sample reads (0, 0, 0)"),
            "\"frozen: every sample reads (0, 0, 0)\"");
  EXPECT_EQ(CsvText("the \"rail\""), "\"the \"\"rail\"\"\"");
  EXPECT_EQ(CsvText("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvText("a\rb"), "\"a\rb\"");
}

}  // namespace
}  // namespace mpcal
