// SPDX-License-Identifier: BSD-3-Clause
// Logs without times (experiments/logs/sample_index.h): a sample index or no time
// column at --sample-rate-hz, the index checked to count by 1, and the forms that
// need the rate refused without it.
#include "experiments/logs/sample_index.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {
namespace {

// 204.8 Hz, the rate of imucal's six-face sessions: 1/R = 0.0048828125, a binary
// fraction, so n / R is exact and the expected times compare with ==.
constexpr double kRateHz = 204.8;

RecordedLog Parse(const std::string& text, const LogTiming& timing,
                  const std::vector<std::string>& specs = {}) {
  return ParseRecordedLog(text, "log.csv", specs, timing);
}

std::string ErrorOf(const std::string& text, const LogTiming& timing,
                    const std::vector<std::string>& specs = {}) {
  try {
    Parse(text, timing, specs);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& text, const LogTiming& timing,
                 const std::vector<std::string>& parts,
                 const std::vector<std::string>& specs = {}) {
  const std::string message = ErrorOf(text, timing, specs);
  ASSERT_FALSE(message.empty()) << text;
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "want '" << part << "' in: " << message;
  }
}

// Rows "n,x,y,z" from index `first`, `rows` of them, with the index column `name`
// (none: no header).
std::string IndexLog(const std::string& name, int first, int rows) {
  std::string text = name.empty() ? "" : name + ",acc_x,acc_y,acc_z\n";
  for (int k = 0; k < rows; ++k) {
    text += std::to_string(first + k) + ",0.1," + std::to_string(k) + ",9.8\n";
  }
  return text;
}

TEST(SampleIndex, AnIndexColumnGivesTimesNOverTheRate) {
  for (const std::string name : {"n_samples", "sample", "Index", "N", ""}) {
    const RecordedLog log =
        Parse(IndexLog(name, 540, 5), {.unit = std::nullopt, .sample_rate_hz = kRateHz});
    ASSERT_EQ(log.t.size(), 5u) << name;
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(log.t[k], static_cast<double>(540 + k) / kRateHz) << name;
      EXPECT_EQ(log.series[0][k].y(), static_cast<double>(k));
    }
    EXPECT_EQ(log.sample_rate_hz, kRateHz);
    EXPECT_EQ(log.columns[0].time, 0);
  }
}

TEST(SampleIndex, NoTimeColumnGivesTimesRowOverTheRate) {
  const std::string headed = "acc_x,acc_y,acc_z\n1,2,3\n4,5,6\n7,8,9\n";
  const std::string plain = "1 2 3\n4 5 6\n7 8 9\n";
  for (const auto& [text, spec] : std::vector<std::pair<std::string, std::string>>{
           {headed, "acc_x,acc_y,acc_z"}, {headed, ""}, {plain, ""}, {plain, "0,1,2"}}) {
    const RecordedLog log =
        Parse(text, {.unit = std::nullopt, .sample_rate_hz = 100.0}, {spec});
    ASSERT_EQ(log.t.size(), 3u) << spec;
    EXPECT_EQ(log.columns[0].time, kNoTimeColumn);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(log.t[k], static_cast<double>(k) / 100.0);
      EXPECT_EQ(log.series[0][k].x(), 1.0 + 3.0 * static_cast<double>(k));
    }
  }
  // The axes alone of a wider log: the other columns are counted, not read.
  const RecordedLog imu =
      Parse("1,2,3,4,5,6\n7,8,9,10,11,12\n",
            {.unit = std::nullopt, .sample_rate_hz = 50.0}, {"0,1,2", "3,4,5"});
  EXPECT_EQ(imu.series[1][1].z(), 12.0);
  EXPECT_EQ(imu.t[1], 0.02);
}

TEST(SampleIndex, AGapARepeatOrAStepBackIsRefusedNamingTheRowAndBothIndices) {
  const LogTiming at_rate{.unit = std::nullopt, .sample_rate_hz = kRateHz};
  const std::string head = "n_samples,acc_x,acc_y,acc_z\n0,1,2,3\n1,1,2,3\n2,1,2,3\n";
  ExpectError(head + "5,1,2,3\n", at_rate,
              {"log.csv:5:", "n_samples", "5 after 2 (line 4)",
               "a gap, 2 samples missing", "--sample-rate-hz"});
  ExpectError(head + "2,1,2,3\n", at_rate,
              {"log.csv:5:", "2 after 2 (line 4)", "a repeat"});
  ExpectError(head + "1,1,2,3\n", at_rate, {"log.csv:5:", "1 after 2", "goes back"});
  // Without a header, and after a comment line: the file's own line numbers.
  ExpectError("0,1,2,3\n# pause\n1,1,2,3\n3,1,2,3\n", at_rate,
              {"log.csv:4:", "column 0", "3 after 1 (line 3)", "1 sample missing"});
  // Not an integer: a time column, not an index.
  ExpectError("0.0,1,2,3\n0.0048828125,1,2,3\n", at_rate,
              {"log.csv:2:", "'0.0048828125' is not a sample index", "--sample-rate-hz"});
  ExpectError("0.5,1,2,3\n1.5,1,2,3\n", at_rate, {"log.csv:1:", "'0.5' is not"});
}

TEST(SampleIndex, AnIndexWithoutTheRateIsRefusedNamingTheFlag) {
  for (const std::string name : {"n_samples", "sample_index", "IDX", "n"}) {
    ExpectError(IndexLog(name, 0, 10), {},
                {"log.csv:1:", name, "named as a sample index", "--sample-rate-hz"});
  }
  // Unnamed, it is read as times (1 Hz in seconds, detected): an index has a name.
  EXPECT_EQ(Parse(IndexLog("", 0, 10), {}).t[3], 3.0);
  // Its unit given or declared says it holds times: read as such.
  EXPECT_EQ(Parse(IndexLog("n", 0, 10),
                  {.unit = TimeUnit::kMilliseconds, .sample_rate_hz = std::nullopt})
                .t[3],
            0.003);
  EXPECT_EQ(Parse("t [ms],x,y,z\n0,1,2,3\n1,1,2,3\n2,1,2,3\n", {}).t[2], 0.002);
}

TEST(SampleIndex, TheRateWithATimeColumnOrATimeUnitIsRefusedNamingBoth) {
  const std::string timed = "t [s],x,y,z\n0.0,1,2,3\n0.01,1,2,3\n";
  ExpectError(timed, {.unit = std::nullopt, .sample_rate_hz = 100.0},
              {"log.csv:1:", "column 0 (t)", "'s'", "--sample-rate-hz", "--columns"});
  ExpectError("#timestamp [ns],x,y,z\n0,1,2,3\n5000000,1,2,3\n",
              {.unit = std::nullopt, .sample_rate_hz = 200.0},
              {"'ns'", "--sample-rate-hz"});
  ExpectError(IndexLog("n_samples", 0, 3),
              {.unit = TimeUnit::kSeconds, .sample_rate_hz = 100.0},
              {"--sample-rate-hz and --time-unit"});
  // The time left out of the spec: the rows at the rate.
  EXPECT_EQ(Parse(timed, {.unit = std::nullopt, .sample_rate_hz = 100.0}, {"x,y,z"}).t[1],
            0.01);
}

TEST(SampleIndex, ARateOutsideThePlausibleOnesOrASpecOfThreeWithoutOneIsRefused) {
  for (const double rate : {0.5, 2e5, -1.0}) {
    ExpectError(IndexLog("", 0, 3), {.unit = std::nullopt, .sample_rate_hz = rate},
                {"--sample-rate-hz", "must be within 1 to 1e+05 Hz"});
  }
  ExpectError("1,2,3\n4,5,6\n", {}, {"needs 4 entries", "--sample-rate-hz"}, {"0,1,2"});
  ExpectError("1,2,3\n4,5,6\n", {.unit = std::nullopt, .sample_rate_hz = 10.0},
              {"needs 4 entries", "got 2"}, {"0,1"});
}

}  // namespace
}  // namespace mpcal::experiments
