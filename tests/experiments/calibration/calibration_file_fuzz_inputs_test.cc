// SPDX-License-Identifier: BSD-3-Clause
// Replays calibration_file_fuzz's inputs in the normal suite (fuzz_inputs.h): the
// seed corpus (tests/fuzz/corpus/calibration_file/) and every input the fuzzer ever
// failed on (tests/fuzz/regressions/calibration_file/), with the target's own checks
// (tests/fuzz/calibration_file_checks.h). Each must give a valid calibration or a
// ConfigError.

#include <gtest/gtest.h>

#include <string>

#include "experiments/calibration/calibration_file.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/fuzz/calibration_file_checks.h"

namespace mpcal::experiments {
namespace {

// The seeds reach both outcomes: the three valid files (one written by calibrate, one
// an IMU's two sensors) and the six broken ones.
TEST(CalibrationFileFuzzInputs, TheSeedCorpusHasValidAndInvalidFiles) {
  const testing::SeedTally seeds = testing::TallySeeds(
      "calibration_file",
      [](const std::string& text) { ParseCalibrationFile(text, "<fuzz>"); });
  EXPECT_EQ(seeds.accepted, 3);
  EXPECT_EQ(seeds.rejected, 6);
}

TEST(CalibrationFileFuzzInputs, EveryInputGivesAValidCalibrationOrAConfigError) {
  testing::ReplayFuzzInputs("calibration_file", [](const std::string& text) {
    return fuzzing::CalibrationFileProblem(ParseCalibrationFile(text, "<fuzz>"));
  });
}

}  // namespace
}  // namespace mpcal::experiments
