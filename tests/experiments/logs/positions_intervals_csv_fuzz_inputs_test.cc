// Replays positions_intervals_csv_fuzz's inputs in the normal suite, under any
// compiler: the seed corpus (tests/fuzz/corpus/positions_intervals_csv/) and every
// input the fuzzer ever failed on (tests/fuzz/regressions/positions_intervals_csv/),
// through the target's own checks (tests/fuzz/positions_intervals_csv_checks.h). Each
// input goes to both readers, and each must give a valid result or its own exception:
// std::invalid_argument for the positions CSV, ConfigError for the intervals.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/user_intervals.h"
#include "sim/position_set.h"
#include "tests/experiments/test_files.h"
#include "tests/fuzz/positions_intervals_csv_checks.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;
using fuzzing::kFuzzSource;

// "" for a valid position set or a std::invalid_argument; else what went wrong.
std::string PositionsOutcome(const std::string& text) {
  try {
    return fuzzing::PositionSetProblem(sim::ParsePositionSetCsv(text, kFuzzSource));
  } catch (const std::invalid_argument&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("an exception other than std::invalid_argument: ") + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

// "" for valid intervals or a ConfigError; else what went wrong.
std::string IntervalsOutcome(const std::string& text) {
  try {
    return fuzzing::UserIntervalsProblem(ParseUserIntervals(text, kFuzzSource));
  } catch (const ConfigError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("an exception other than ConfigError: ") + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

struct Tally {
  int valid = 0;
  int rejected = 0;
};

// The seeds reach both outcomes of each reader: three positions files (a samples
// column, CRLF, seven-digit directions) and three interval lists (a header and
// comments, a byte-order mark and CRLF, blanks) are valid for their reader; the
// positions reader refuses its three broken files and the seven interval lists, the
// intervals reader its four broken lists and the six positions files.
TEST(PositionsIntervalsCsvFuzzInputs, TheSeedCorpusHasValidAndInvalidFilesOfBoth) {
  Tally positions, intervals;
  for (const fs::path& file :
       testing::FuzzInputs("positions_intervals_csv", {"corpus"})) {
    const std::string text = testing::ReadFile(file);
    try {
      sim::ParsePositionSetCsv(text, kFuzzSource);
      ++positions.valid;
    } catch (const std::invalid_argument&) {
      ++positions.rejected;
    }
    try {
      ParseUserIntervals(text, kFuzzSource);
      ++intervals.valid;
    } catch (const ConfigError&) {
      ++intervals.rejected;
    }
  }
  EXPECT_EQ(positions.valid, 3);
  EXPECT_EQ(positions.rejected, 10);
  EXPECT_EQ(intervals.valid, 3);
  EXPECT_EQ(intervals.rejected, 10);
}

TEST(PositionsIntervalsCsvFuzzInputs, EveryInputGivesAValidResultOrTheReadersError) {
  const std::vector<fs::path> files = testing::FuzzInputs("positions_intervals_csv");
  ASSERT_FALSE(files.empty()) << "no input replayed: the seed corpus is missing";
  for (const fs::path& file : files) {
    const std::string text = testing::ReadFile(file);
    EXPECT_EQ(PositionsOutcome(text), "") << file;
    EXPECT_EQ(IntervalsOutcome(text), "") << file;
  }
}

}  // namespace
}  // namespace mpcal::experiments
