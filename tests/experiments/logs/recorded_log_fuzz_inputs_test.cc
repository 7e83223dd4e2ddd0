// Replays recorded_log_fuzz's inputs in the normal suite, under any compiler: the seed
// corpus (tests/fuzz/corpus/recorded_log/) and every input the fuzzer ever failed on
// (tests/fuzz/regressions/recorded_log/), through the target's own code
// (tests/fuzz/recorded_log_input.h). Each must give a valid log or a ConfigError.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "tests/experiments/test_files.h"
#include "tests/fuzz/recorded_log_input.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;

// "" for a valid log or a ConfigError; else what went wrong.
std::string OutcomeOf(const std::string& bytes) {
  const fuzzing::RecordedLogInput input = fuzzing::SplitRecordedLogInput(bytes);
  try {
    return fuzzing::RecordedLogProblem(ParseRecordedLog(input.log, "<fuzz>", input.specs),
                                       input);
  } catch (const ConfigError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("an exception other than ConfigError: ") + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

TEST(RecordedLogFuzzInputs, TheSeedCorpusHasValidAndInvalidLogs) {
  const std::vector<fs::path> seeds = testing::FuzzInputs("recorded_log", {"corpus"});
  int valid = 0;
  int rejected = 0;
  for (const fs::path& file : seeds) {
    const std::string bytes = testing::ReadFile(file);
    const fuzzing::RecordedLogInput input = fuzzing::SplitRecordedLogInput(bytes);
    try {
      ParseRecordedLog(input.log, "<fuzz>", input.specs);
      ++valid;
    } catch (const ConfigError&) {
      ++rejected;
    }
  }
  EXPECT_GE(valid, 5);
  EXPECT_GE(rejected, 3);
}

TEST(RecordedLogFuzzInputs, EveryInputGivesAValidLogOrAConfigError) {
  const std::vector<fs::path> files = testing::FuzzInputs("recorded_log");
  ASSERT_FALSE(files.empty()) << "no input replayed: the seed corpus is missing";
  for (const fs::path& file : files) {
    EXPECT_EQ(OutcomeOf(testing::ReadFile(file)), "") << file;
  }
}

}  // namespace
}  // namespace mpcal::experiments
