// Replays the fuzzers' inputs in the normal suite, under any compiler: the seed
// corpus (tests/fuzz/corpus/<target>/) and every input a fuzzer ever failed on
// (tests/fuzz/regressions/<target>/). Each must parse or be rejected with a
// ConfigError; any other exception fails here, a crash or hang fails the test run.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/published_table.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// "" when `parse` returns or throws ConfigError; else what escaped it.
std::string EscapedFrom(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const ConfigError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("an exception other than ConfigError: ") + e.what();
  } catch (...) {
    return "an exception not derived from std::exception";
  }
  return "";
}

// And a study accepted reads back as itself once written (the fuzzer's property).
TEST(FuzzRegressions, StudyConfigInputsParseOrThrowConfigError) {
  const std::vector<fs::path> files = testing::FuzzInputs("study_config");
  ASSERT_FALSE(files.empty()) << "no input replayed: the seed corpus is missing";
  int accepted = 0;
  for (const fs::path& file : files) {
    const std::string text = ReadBytes(file);
    EXPECT_EQ(EscapedFrom([&] {
                const StudyConfig study = ParseStudyConfig(text, "<fuzz>");
                ++accepted;
                EXPECT_EQ(ParseStudyConfig(WriteStudyYaml(study), "<written>"), study)
                    << file;
              }),
              "")
        << file;
  }
  EXPECT_GT(accepted, 0) << "no input was a study: the round trip was not tried";
}

TEST(FuzzRegressions, PublishedTableInputsParseOrThrowConfigError) {
  const std::vector<fs::path> files = testing::FuzzInputs("published_table");
  ASSERT_FALSE(files.empty()) << "no input replayed: the seed corpus is missing";
  for (const fs::path& file : files) {
    std::istringstream in(ReadBytes(file));
    EXPECT_EQ(EscapedFrom([&] { ReadPublishedTable(in, "<fuzz>"); }), "") << file;
  }
}

}  // namespace
}  // namespace mpcal::experiments
