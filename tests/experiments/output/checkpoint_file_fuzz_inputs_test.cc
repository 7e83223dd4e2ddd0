// SPDX-License-Identifier: BSD-3-Clause
// Replays checkpoint_file_fuzz's inputs in the normal suite (fuzz_inputs.h): the
// seed corpus (tests/fuzz/corpus/checkpoint_file/) and every input the fuzzer ever
// failed on (tests/fuzz/regressions/checkpoint_file/), through the target's own code
// (tests/fuzz/checkpoint_file_checks.h): each input as it is and with its payload's
// checksum must give a valid checkpoint or a ConfigError.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "experiments/output/checkpoint_file.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/experiments/test_files.h"
#include "tests/fuzz/checkpoint_file_checks.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;

// "" for a valid checkpoint or a ConfigError; else what went wrong.
std::string CheckpointProblemOf(const std::string& text) {
  return testing::ProblemOf(
      [&] { return fuzzing::CheckpointProblem(ParseCheckpoint(text, "<fuzz>"), text); });
}

bool Accepted(const std::string& text) {
  return testing::Accepts([&] { ParseCheckpoint(text, "<fuzz>"); });
}

// The seeds reach both outcomes as they are: the checkpoints interrupted runs wrote
// are accepted, three of release 0.1 (format_version 2: one of a population with
// sketches, yields and navigation cells; one with blanks around its fields, the
// same content) and three of this version (format_3_*: two sensors, a population
// with navigation cells, the gyroscope by integration), and the seven broken ones
// (of release 0.1) refused. With their payload's checksum (all but the truncated
// one, not JSON), those broken only in the checksum or by the NULs after the text
// (which the re-written text drops) are accepted too, the four others still refused
// by the checks after it.
TEST(CheckpointFileFuzzInputs, TheSeedCorpusHasValidAndInvalidCheckpoints) {
  int valid = 0, rejected = 0, valid_stamped = 0, rejected_stamped = 0;
  for (const fs::path& file : testing::FuzzInputs("checkpoint_file", {"corpus"})) {
    const std::string text = testing::ReadFile(file);
    ++(Accepted(text) ? valid : rejected);
    if (const std::optional<std::string> stamped = fuzzing::WithMatchingChecksum(text)) {
      ++(Accepted(*stamped) ? valid_stamped : rejected_stamped);
    }
  }
  EXPECT_EQ(valid, 6);
  EXPECT_EQ(rejected, 7);
  EXPECT_EQ(valid_stamped, 8);
  EXPECT_EQ(rejected_stamped, 4);
}

TEST(CheckpointFileFuzzInputs, EveryInputGivesAValidCheckpointOrAConfigError) {
  testing::ForEachFuzzInput("checkpoint_file", [](const std::string& text) {
    EXPECT_EQ(CheckpointProblemOf(text), "");
    if (const std::optional<std::string> stamped = fuzzing::WithMatchingChecksum(text)) {
      EXPECT_EQ(CheckpointProblemOf(*stamped), "") << "with its payload's checksum";
    }
  });
}

}  // namespace
}  // namespace mpcal::experiments
