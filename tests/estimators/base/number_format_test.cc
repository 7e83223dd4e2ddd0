// SPDX-License-Identifier: BSD-3-Clause
// The text cells of CSV files: quoted only when a comma, quote or line end would
// otherwise break the row into other columns.
#include "estimators/base/number_format.h"

#include <gtest/gtest.h>

namespace mpcal {
namespace {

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
