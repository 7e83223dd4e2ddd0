// Replays calibration_file_fuzz's inputs in the normal suite, under any compiler: the
// seed corpus (tests/fuzz/corpus/calibration_file/) and every input the fuzzer ever
// failed on (tests/fuzz/regressions/calibration_file/), with the target's own checks
// (tests/fuzz/calibration_file_checks.h). Each must give a valid calibration or a
// ConfigError.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/calibration/calibration_file.h"
#include "tests/experiments/test_files.h"
#include "tests/fuzz/calibration_file_checks.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;

// "" for a valid calibration or a ConfigError; else what went wrong.
std::string OutcomeOf(const std::string& text) {
  try {
    return fuzzing::CalibrationFileProblem(ParseCalibrationFile(text, "<fuzz>"));
  } catch (const ConfigError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("an exception other than ConfigError: ") + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
}

// The seeds reach both outcomes: the three valid files (one written by calibrate, one
// an IMU's two sensors) and the six broken ones.
TEST(CalibrationFileFuzzInputs, TheSeedCorpusHasValidAndInvalidFiles) {
  int valid = 0, rejected = 0;
  for (const fs::path& file : testing::FuzzInputs("calibration_file", {"corpus"})) {
    try {
      ParseCalibrationFile(testing::ReadFile(file), "<fuzz>");
      ++valid;
    } catch (const ConfigError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(valid, 3);
  EXPECT_EQ(rejected, 6);
}

TEST(CalibrationFileFuzzInputs, EveryInputGivesAValidCalibrationOrAConfigError) {
  const std::vector<fs::path> files = testing::FuzzInputs("calibration_file");
  ASSERT_FALSE(files.empty()) << "no input replayed: the seed corpus is missing";
  for (const fs::path& file : files) {
    EXPECT_EQ(OutcomeOf(testing::ReadFile(file)), "") << file;
  }
}

}  // namespace
}  // namespace mpcal::experiments
