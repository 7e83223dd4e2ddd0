// SPDX-License-Identifier: BSD-3-Clause
// Replays recorded_log_fuzz's inputs in the normal suite (fuzz_inputs.h): the seed
// corpus (tests/fuzz/corpus/recorded_log/) and every input the fuzzer ever failed on
// (tests/fuzz/regressions/recorded_log/), through the target's own code
// (tests/fuzz/recorded_log_input.h). Each must give a valid log or a ConfigError.

#include <gtest/gtest.h>

#include <string>

#include "tests/experiments/fuzz_inputs.h"
#include "tests/fuzz/recorded_log_input.h"

namespace mpcal::experiments {
namespace {

TEST(RecordedLogFuzzInputs, TheSeedCorpusHasValidAndInvalidLogs) {
  const testing::SeedTally seeds =
      testing::TallySeeds("recorded_log", [](const std::string& bytes) {
        const fuzzing::RecordedLogInput input = fuzzing::SplitRecordedLogInput(bytes);
        ParseRecordedLog(input.log, "<fuzz>", input.specs);
      });
  EXPECT_GE(seeds.accepted, 5);
  EXPECT_GE(seeds.rejected, 3);
  // At a sample rate, the seeds of sample indices and of logs without a time column
  // are read, and one that skips an index is not.
  const testing::SeedTally at_rate =
      testing::TallySeeds("recorded_log", [](const std::string& bytes) {
        const fuzzing::RecordedLogInput input = fuzzing::SplitRecordedLogInput(bytes);
        ParseRecordedLog(
            input.log, "<fuzz>", input.specs,
            {.unit = std::nullopt, .sample_rate_hz = fuzzing::kFuzzSampleRateHz});
      });
  EXPECT_GE(at_rate.accepted, 3);
  EXPECT_GE(at_rate.rejected, 3);
}

TEST(RecordedLogFuzzInputs, EveryInputGivesAValidLogOrAConfigError) {
  testing::ReplayFuzzInputs("recorded_log", [](const std::string& bytes) {
    const fuzzing::RecordedLogInput input = fuzzing::SplitRecordedLogInput(bytes);
    return fuzzing::RecordedLogProblem(ParseRecordedLog(input.log, "<fuzz>", input.specs),
                                       input);
  });
}

TEST(RecordedLogFuzzInputs, EveryInputAtASampleRateGivesAValidLogOrAConfigError) {
  testing::ReplayFuzzInputs("recorded_log", [](const std::string& bytes) {
    const fuzzing::RecordedLogInput input = fuzzing::SplitRecordedLogInput(bytes);
    return fuzzing::RecordedLogProblem(
        ParseRecordedLog(
            input.log, "<fuzz>", input.specs,
            {.unit = std::nullopt, .sample_rate_hz = fuzzing::kFuzzSampleRateHz}),
        input);
  });
}

// The text checks under small limits, against their recount, on every input; the
// corpus reaches each limit (NUL bytes, long lines, many lines, CR-only ends).
TEST(RecordedLogFuzzInputs, TheTextChecksRefuseExactlyTheTextsBeyondTheirLimits) {
  testing::ReplayFuzzInputs("recorded_log", [](const std::string& bytes) {
    return fuzzing::TextCheckProblem(fuzzing::SplitRecordedLogInput(bytes).log);
  });
}

}  // namespace
}  // namespace mpcal::experiments
