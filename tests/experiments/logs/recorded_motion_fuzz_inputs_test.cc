// SPDX-License-Identifier: BSD-3-Clause
// Replays recorded_motion_fuzz's inputs in the normal suite (fuzz_inputs.h): the seed
// corpus (tests/fuzz/corpus/recorded_motion/) and every input the fuzzer ever failed
// on (tests/fuzz/regressions/recorded_motion/), through the target's own checks
// (tests/fuzz/recorded_motion_checks.h): each gives a valid motion or
// std::invalid_argument. (Here beside the positions CSV's replay: the test helpers are
// the experiments tests'.)

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "sim/recorded_motion.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/fuzz/recorded_motion_checks.h"

namespace mpcal::experiments {
namespace {

// The seeds reach both outcomes: two motions are valid (two rests with a move, three
// with CRLF line ends), six files are refused (a repeated time, a NaN, six fields,
// one rest, another header, a NUL byte in a row).
TEST(RecordedMotionFuzzInputs, TheSeedCorpusHasValidAndInvalidFiles) {
  const testing::SeedTally tally =
      testing::TallySeeds<std::invalid_argument>("recorded_motion", [](const auto& text) {
        sim::ParseRecordedMotionCsv(text, sim::fuzzing::kFuzzSource);
      });
  EXPECT_EQ(tally.accepted, 2);
  EXPECT_EQ(tally.rejected, 6);
}

TEST(RecordedMotionFuzzInputs, EveryInputGivesAValidMotionOrTheReadersError) {
  testing::ForEachFuzzInput("recorded_motion", [](const std::string& text) {
    EXPECT_EQ(testing::ProblemOf<std::invalid_argument>([&] {
                return sim::fuzzing::RecordedMotionProblem(
                    sim::ParseRecordedMotionCsv(text, sim::fuzzing::kFuzzSource));
              }),
              "");
  });
}

}  // namespace
}  // namespace mpcal::experiments
