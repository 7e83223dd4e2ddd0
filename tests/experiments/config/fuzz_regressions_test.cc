// SPDX-License-Identifier: BSD-3-Clause
// Replays the study-file and published-table fuzzers' inputs in the normal suite
// (fuzz_inputs.h): the seed corpus (tests/fuzz/corpus/<target>/) and every input a
// fuzzer ever failed on (tests/fuzz/regressions/<target>/). Each must parse or be
// rejected with a ConfigError; any other exception fails here, a crash or hang fails
// the test run.

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "experiments/config/published_table.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "tests/experiments/fuzz_inputs.h"

namespace mpcal::experiments {
namespace {

// And a study accepted reads back as itself once written (the fuzzer's property).
TEST(FuzzRegressions, StudyConfigInputsParseOrThrowConfigError) {
  const int studies =
      testing::ReplayFuzzInputs("study_config", [](const std::string& text) {
        const StudyConfig study = ParseStudyConfig(text, "<fuzz>");
        EXPECT_EQ(ParseStudyConfig(WriteStudyYaml(study), "<written>"), study);
        return std::string();
      });
  EXPECT_GT(studies, 0) << "no input was a study: the round trip was not tried";
}

TEST(FuzzRegressions, PublishedTableInputsParseOrThrowConfigError) {
  testing::ReplayFuzzInputs("published_table", [](const std::string& text) {
    std::istringstream in(text);
    ReadPublishedTable(in, "<fuzz>");
    return std::string();
  });
}

}  // namespace
}  // namespace mpcal::experiments
