// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/user_intervals.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments {
namespace {

// The message of the ConfigError that `parse` throws; "" when it returns.
template <typename Parse>
std::string ErrorOf(Parse parse) {
  try {
    parse();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectParseError(const std::string& text, int line, const std::string& fragment) {
  const std::string message = ErrorOf([&] { ParseUserIntervals(text, "cuts.csv"); });
  const std::string where = "cuts.csv:" + std::to_string(line) + ": ";
  EXPECT_EQ(message.rfind(where, 0), 0u) << "want " << where << " in: " << message;
  EXPECT_NE(message.find(fragment), std::string::npos)
      << "want '" << fragment << "' in: " << message;
}

TEST(UserIntervals, ReadsRowsWithAnOptionalHeaderAndComments) {
  const std::vector<UserInterval> with_header = ParseUserIntervals(
      "# dwells\r\nt_start_s,t_end_s\r\n1,2.5 # first\r\n\r\n3 4\r\n", "cuts.csv");
  ASSERT_EQ(with_header.size(), 2u);
  EXPECT_EQ(with_header[0].start_s, 1.0);
  EXPECT_EQ(with_header[0].end_s, 2.5);
  EXPECT_EQ(with_header[0].line, 3);
  EXPECT_EQ(with_header[1].start_s, 3.0);
  EXPECT_EQ(with_header[1].line, 5);
  EXPECT_EQ(ParseUserIntervals("1,2\n", "cuts.csv").size(), 1u);
}

TEST(UserIntervals, ReadsAFile) {
  const testing::TempDir dir = testing::FreshTempDir("user_intervals");
  std::filesystem::create_directories(dir.path());
  std::ofstream(dir / "cuts.csv") << "t_start_s,t_end_s\n0.5,1.5\n";
  const UserIntervalFile read = ReadUserIntervals(dir / "cuts.csv");
  EXPECT_EQ(read.source, (dir / "cuts.csv").string());
  ASSERT_EQ(read.intervals.size(), 1u);
  EXPECT_EQ(read.intervals[0].end_s, 1.5);
  EXPECT_NE(ErrorOf([&] {
              ReadUserIntervals(dir / "absent.csv");
            }).find("cannot read the list of intervals"),
            std::string::npos);
}

// calibrate's intervals.csv (its header as calibration_report.cc writes it): the rows
// with used = true, whatever the other columns hold (a rejected row's reason has blanks
// and commas, past the used column).
constexpr char kCalibrateHeader[] =
    "interval,kind,start_s,end_s,samples,mean_x,mean_y,mean_z,std_x,std_y,std_z,used,"
    "reason,standardized_residual,outlier\n";

TEST(UserIntervals, ReadsTheUsedRowsOfCalibratesIntervalsCsv) {
  const std::string text =
      std::string(kCalibrateHeader) +
      "0,static,0.01,35.004,3500,1,2,3,0.1,0.1,0.1,true,,0.5,false\n"
      "1,static,37.5,37.52,3,1,2,3,0.1,0.1,0.1,false,too short: static for 0.02 s, "
      "less than two samples left inside the margins of 5 samples,,\n"
      "2,static,39.25,43.125,388,1,2,3,0.1,0.1,0.1,true,,,false\n";
  const std::vector<UserInterval> read = ParseUserIntervals(text, "cal/intervals.csv");
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].start_s, 0.01);
  EXPECT_EQ(read[0].end_s, 35.004);
  EXPECT_EQ(read[0].line, 2);
  EXPECT_EQ(read[1].start_s, 39.25);
  EXPECT_EQ(read[1].line, 4);
  // The columns found by name, in any order and with others around them.
  const std::vector<UserInterval> reordered =
      ParseUserIntervals("used end_s note start_s\ntrue 2 x 1\nfalse 4 y 3\n", "c.csv");
  ASSERT_EQ(reordered.size(), 1u);
  EXPECT_EQ(reordered[0].start_s, 1.0);
  EXPECT_EQ(reordered[0].end_s, 2.0);
}

TEST(UserIntervalsErrors, CalibratesFormNamesItsLine) {
  const std::string h = kCalibrateHeader;
  ExpectParseError(h + "0,static,1,2,3,1,2,3,0.1,0.1,0.1,false,short,,\n", 2,
                   "the file has no used intervals (used = true)");
  ExpectParseError(h + "0,static,1,2,3,1,2,3,0.1,0.1,0.1,yes,,,\n", 2,
                   "used: 'yes' must be true or false");
  ExpectParseError(h + "0,static,1,2,3,1,2,3,0.1,0.1,0.1,1,,,\n", 2,
                   "used: '1' must be true or false");
  ExpectParseError(h + "0,static,1,2\n", 2,
                   "expected at least 12 fields (the header's up to used), got 4");
  ExpectParseError(h + "0,static,1,x,3,1,2,3,0.1,0.1,0.1,true,,,\n", 2,
                   "end_s: 'x' is not a decimal number");
  ExpectParseError(h + "0,static,1,2,3,1,2,3,0.1,0.1,0.1,true,,,\n" +
                       "1,static,1.5,3,3,1,2,3,0.1,0.1,0.1,true,,,\n",
                   3, "overlaps [1, 2] s (line 2)");
  ExpectParseError("interval,start_s,end_s\n0,1,2\n", 1,
                   "or that of calibrate's intervals.csv, with the columns start_s, "
                   "end_s and used");
}

TEST(UserIntervalsErrors, EachNamesItsLine) {
  ExpectParseError("# nothing\n", 1, "the file has no intervals");
  ExpectParseError("start,end\n1,2\n", 1, "the header must be t_start_s,t_end_s");
  ExpectParseError("t_start_s,t_end_s,used\n1,2,true\n", 1,
                   "the header must be t_start_s,t_end_s");
  ExpectParseError("1,2\n3,4,5\n", 2, "expected 2 fields (t_start_s,t_end_s), got 3");
  ExpectParseError("1,2\n# c\n3,x\n", 3, "t_end_s: 'x' is not a decimal number");
  ExpectParseError("nan,2\n", 1, "t_start_s: 'nan' must be finite");
  ExpectParseError("1,2\n4,3\n", 2, "the interval [4, 3] s must start before it ends");
  ExpectParseError("1,2\n2,2\n", 2, "must start before it ends");
  ExpectParseError(
      "5,6\n1,2\n", 2,
      "the interval [1, 2] s is out of order: it starts before [5, 6] s (line 1)");
  ExpectParseError("1,3\n2,4\n", 2, "the interval [2, 4] s overlaps [1, 3] s (line 1)");
  ExpectParseError("1,3\n3,4\n", 2, "overlaps");
}

TEST(UserIntervals, RecordsTheSamplesInEachInterval) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<Eigen::Vector3d> x = {{0, 0, 0}, {1, 2, 3}, {3, 2, 1},
                                          {9, 9, 9}, {4, 4, 4}, {6, 6, 6}};
  const std::vector<LogInterval> records = UserIntervalRecords(
      {"cuts.csv", ParseUserIntervals("0.05,0.2\n0.4,0.5\n", "cuts.csv")}, t, x,
      "log.csv");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].begin, 1u);
  EXPECT_EQ(records[0].end, 3u);  // t = 0.1 and 0.2: both ends are inside
  EXPECT_EQ(records[0].mean, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(records[0].kind, IntervalKind::kStatic);
  EXPECT_TRUE(records[0].used);
  EXPECT_EQ(records[1].begin, 4u);
  EXPECT_EQ(records[1].end, 6u);
  EXPECT_EQ(records[1].mean, Eigen::Vector3d(5, 5, 5));
}

TEST(UserIntervalsErrors, IntervalsOutsideTheLogOrWithoutSamples) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3};
  const std::vector<Eigen::Vector3d> x(4, Eigen::Vector3d::Zero());
  const auto error = [&](const std::string& text) {
    return ErrorOf([&] {
      UserIntervalRecords({"cuts.csv", ParseUserIntervals(text, "cuts.csv")}, t, x,
                          "log.csv");
    });
  };
  EXPECT_EQ(
      error("0,0.1\n# c\n0.2,0.35\n"),
      "cuts.csv:3: the interval [0.2, 0.35] s is not within the time of the log log.csv "
      "[0, 0.3] s");
  EXPECT_EQ(
      error("-1,0.1\n").rfind("cuts.csv:1: the interval [-1, 0.1] s is not within", 0),
      0u);
  EXPECT_EQ(error("0.12,0.18\n"),
            "cuts.csv:1: the interval [0.12, 0.18] s holds 0 samples of the log log.csv, "
            "fewer than 2");
  EXPECT_NE(error("0.15,0.25\n").find("holds 1 sample of the log log.csv"),
            std::string::npos);
  // Every bad row is named at its own line of the intervals' file, never the log's.
  EXPECT_EQ(error("0,0.1\n0.2,0.3\n\n# late\n0.31,0.5\n").rfind("cuts.csv:5: ", 0), 0u);
  EXPECT_EQ(error("t_start_s,t_end_s\n-0.1,0.1\n").rfind("cuts.csv:2: ", 0), 0u);
}

// The text rules of the log: CR-only ends read, another separator named, binary data
// refused while the file is read (a sparse file of 2 GiB, /dev/zero).
TEST(UserIntervals, CrOnlyEndsAnotherSeparatorAndBinaryData) {
  const std::vector<UserInterval> cr =
      ParseUserIntervals("t_start_s,t_end_s\r0.5,1.5\r2,3\r", "cuts.csv");
  ASSERT_EQ(cr.size(), 2u);
  EXPECT_EQ(cr[1].line, 3);
  ExpectParseError("0.5;1.5\n2;3\n", 1, "the file seems to use ';' between fields");
  EXPECT_EQ(ErrorOf([] {
              ParseUserIntervals(std::string("0.5,1.5\n2,\0"
                                             "3\n",
                                             11),
                                 "cuts.csv");
            }),
            "cuts.csv: binary or NUL data (a NUL byte at byte 10, line 2): a list of "
            "intervals is text");
  const testing::TempDir dir = testing::FreshTempDir("user_intervals_binary");
  const std::filesystem::path sparse = testing::SparseFile(dir / "sparse.csv");
  EXPECT_NE(ErrorOf([&] { ReadUserIntervals(sparse); }).find("binary or NUL data"),
            std::string::npos);
  if (std::filesystem::exists("/dev/zero")) {
    EXPECT_NE(ErrorOf([] { ReadUserIntervals("/dev/zero"); }).find("binary or NUL data"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace mpcal::experiments
