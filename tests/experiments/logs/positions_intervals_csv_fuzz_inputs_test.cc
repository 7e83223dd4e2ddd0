// SPDX-License-Identifier: BSD-3-Clause
// Replays positions_intervals_csv_fuzz's inputs in the normal suite (fuzz_inputs.h):
// the seed corpus (tests/fuzz/corpus/positions_intervals_csv/) and every input the
// fuzzer ever failed on (tests/fuzz/regressions/positions_intervals_csv/), through
// the target's own checks (tests/fuzz/positions_intervals_csv_checks.h). Each input
// goes to both readers, and each must give a valid result or its own exception:
// std::invalid_argument for the positions CSV, ConfigError for the intervals.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "experiments/logs/user_intervals.h"
#include "sim/position_set.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/fuzz/positions_intervals_csv_checks.h"

namespace mpcal::experiments {
namespace {

using fuzzing::kFuzzSource;

// "" for a valid position set or a std::invalid_argument; else what went wrong.
std::string PositionsProblem(const std::string& text) {
  return testing::ProblemOf<std::invalid_argument>([&] {
    return fuzzing::PositionSetProblem(sim::ParsePositionSetCsv(text, kFuzzSource));
  });
}

// "" for valid intervals or a ConfigError; else what went wrong.
std::string IntervalsProblem(const std::string& text) {
  return testing::ProblemOf([&] {
    return fuzzing::UserIntervalsProblem(ParseUserIntervals(text, kFuzzSource));
  });
}

// The seeds reach both outcomes of each reader: three positions files (a samples
// column, CRLF, seven-digit directions) and five interval lists (a header and
// comments, a byte-order mark and CRLF, blanks, calibrate's intervals.csv, CR-only
// line ends) are valid for their reader; the positions reader refuses its four broken
// files (one with a NUL byte) and the twelve interval lists, the intervals reader its
// seven broken lists (calibrate's with no row used, ';' separators, a NUL byte among
// them) and the seven positions files.
TEST(PositionsIntervalsCsvFuzzInputs, TheSeedCorpusHasValidAndInvalidFilesOfBoth) {
  const testing::SeedTally positions = testing::TallySeeds<std::invalid_argument>(
      "positions_intervals_csv",
      [](const std::string& text) { sim::ParsePositionSetCsv(text, kFuzzSource); });
  const testing::SeedTally intervals = testing::TallySeeds(
      "positions_intervals_csv",
      [](const std::string& text) { ParseUserIntervals(text, kFuzzSource); });
  EXPECT_EQ(positions.accepted, 3);
  EXPECT_EQ(positions.rejected, 16);
  EXPECT_EQ(intervals.accepted, 5);
  EXPECT_EQ(intervals.rejected, 14);
}

TEST(PositionsIntervalsCsvFuzzInputs, EveryInputGivesAValidResultOrTheReadersError) {
  testing::ForEachFuzzInput("positions_intervals_csv", [](const std::string& text) {
    EXPECT_EQ(PositionsProblem(text), "");
    EXPECT_EQ(IntervalsProblem(text), "");
  });
}

}  // namespace
}  // namespace mpcal::experiments
