// SPDX-License-Identifier: BSD-3-Clause
// Replays imucal_sections_fuzz's inputs in the normal suite (fuzz_inputs.h): the
// seed corpus (tests/fuzz/corpus/imucal_sections/) and every input the fuzzer ever
// failed on (tests/fuzz/regressions/imucal_sections/), with the target's own checks
// (tests/fuzz/imucal_sections_checks.h). Each must keep them or give a ConfigError.

#include <gtest/gtest.h>

#include <string>

#include "experiments/logs/imucal_sections.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/fuzz/imucal_sections_checks.h"

namespace mpcal::experiments {
namespace {

// The seeds reach both outcomes: three lists read (nine sections, the faces alone,
// one ending beyond the checks' log) and six broken ones.
TEST(ImucalSectionsFuzzInputs, TheSeedCorpusHasValidAndInvalidLists) {
  const testing::SeedTally seeds = testing::TallySeeds(
      "imucal_sections",
      [](const std::string& text) { ParseImucalSections(text, "<fuzz>"); });
  EXPECT_EQ(seeds.accepted, 3);
  EXPECT_EQ(seeds.rejected, 6);
}

TEST(ImucalSectionsFuzzInputs, EveryInputKeepsTheChecksOrGivesAConfigError) {
  testing::ReplayFuzzInputs("imucal_sections", fuzzing::ImucalSectionsProblem);
}

}  // namespace
}  // namespace mpcal::experiments
