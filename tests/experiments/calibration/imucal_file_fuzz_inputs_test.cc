// SPDX-License-Identifier: BSD-3-Clause
// Replays imucal_file_fuzz's inputs in the normal suite (fuzz_inputs.h): the seed
// corpus (tests/fuzz/corpus/imucal_file/) and every input the fuzzer ever failed on
// (tests/fuzz/regressions/imucal_file/), with the target's own checks
// (tests/fuzz/imucal_file_checks.h). Each must keep them or give a ConfigError.

#include <gtest/gtest.h>

#include <string>

#include "experiments/calibration/imucal_file.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/fuzz/imucal_file_checks.h"

namespace mpcal::experiments {
namespace {

// The seeds reach both outcomes: three files read (an IMU's, an accelerometer's
// alone, one with a g-sensitivity that apply refuses) and six broken ones.
TEST(ImucalFileFuzzInputs, TheSeedCorpusHasValidAndInvalidFiles) {
  const testing::SeedTally seeds = testing::TallySeeds(
      "imucal_file", [](const std::string& text) { ParseImucalJson(text, "<fuzz>"); });
  EXPECT_EQ(seeds.accepted, 3);
  EXPECT_EQ(seeds.rejected, 6);
}

TEST(ImucalFileFuzzInputs, EveryInputReadsBackAsItselfOrGivesAConfigError) {
  testing::ReplayFuzzInputs("imucal_file", fuzzing::ImucalFileProblem);
}

}  // namespace
}  // namespace mpcal::experiments
