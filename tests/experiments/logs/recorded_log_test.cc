// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/recorded_log.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments {
namespace {

RecordedLog Parse(const std::string& text, const std::vector<std::string>& specs = {}) {
  return ParseRecordedLog(text, "log.csv", specs);
}

// The message of the ConfigError that parsing `text` throws; "" when it parses.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& specs = {}) {
  try {
    Parse(text, specs);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The message of the ConfigError that reading the file throws; "" when it reads.
std::string ErrorOfFile(const std::filesystem::path& path) {
  try {
    ReadRecordedLog(path, {});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The error starts with "log.csv:<line>: " and holds `fragment`.
void ExpectError(const std::string& text, const std::vector<std::string>& specs, int line,
                 const std::string& fragment) {
  const std::string message = ErrorOf(text, specs);
  const std::string where = "log.csv:" + std::to_string(line) + ": ";
  EXPECT_EQ(message.rfind(where, 0), 0u) << "want " << where << " in: " << message;
  EXPECT_NE(message.find(fragment), std::string::npos)
      << "want '" << fragment << "' in: " << message;
}

TEST(RecordedLog, ReadsACommaSeparatedLogWithAHeader) {
  const RecordedLog log = Parse("t,x,y,z\n0,1,2,3\n0.01,-4.5,5e-3,+6\n");
  EXPECT_EQ(log.path, "log.csv");
  EXPECT_EQ(log.header, (std::vector<std::string>{"t", "x", "y", "z"}));
  EXPECT_EQ(log.t, (std::vector<double>{0.0, 0.01}));
  ASSERT_EQ(log.series.size(), 1u);
  ASSERT_EQ(log.series[0].size(), 2u);
  EXPECT_EQ(log.series[0][0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(log.series[0][1], Eigen::Vector3d(-4.5, 5e-3, 6));
  EXPECT_EQ(log.line, (std::vector<int>{2, 3}));
}

TEST(RecordedLog, ReadsWhitespaceSeparatedFieldsWithoutAHeader) {
  const RecordedLog log = Parse("  0 1 2 3\n0.01\t4  5\t 6   \n");
  EXPECT_TRUE(log.header.empty());
  EXPECT_EQ(log.t, (std::vector<double>{0.0, 0.01}));
  EXPECT_EQ(log.series[0][1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(log.line, (std::vector<int>{1, 2}));
}

TEST(RecordedLog, CrlfCommentsAndBlankLinesKeepTheFileLineNumbers) {
  const RecordedLog log = Parse(
      "\xEF\xBB\xBF# recorded on the bench\r\n\r\nt, x, y, z # names\r\n0,1,2,3\r\n"
      "# a pause\r\n   \r\n0.5,4,5,6 # after the data\r\n1,7,8,9");
  EXPECT_EQ(log.header, (std::vector<std::string>{"t", "x", "y", "z"}));
  EXPECT_EQ(log.t, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(log.series[0][2], Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(log.line, (std::vector<int>{4, 7, 8}));
}

TEST(RecordedLog, RecordsTheSizeAndSha256OfTheBytes) {
  const std::string text = "t,x,y,z\n0,1,2,3\n";
  const RecordedLog log = Parse(text);
  EXPECT_EQ(log.bytes, text.size());
  // sha256sum of the same 16 bytes.
  EXPECT_EQ(log.sha256,
            "55b382dc5886727825e58046e65730f17d7e69bc907d0809fecbc72041e104b4");
}

constexpr char kImuLog[] =
    "time,ax,ay,az,gx,gy,gz\n"
    "0.00,1,2,3,10,20,30\n"
    "0.01,4,5,6,40,50,60\n";

TEST(RecordedLog, ReadsASevenColumnImuLogOnceForBothSensors) {
  for (const auto& specs : {std::vector<std::string>{"time,ax,ay,az", "time,gx,gy,gz"},
                            std::vector<std::string>{"0,1,2,3", "0 4 5 6"}}) {
    const RecordedLog log = Parse(kImuLog, specs);
    ASSERT_EQ(log.series.size(), 2u);
    EXPECT_EQ(log.series[0][1], Eigen::Vector3d(4, 5, 6));
    EXPECT_EQ(log.series[1][1], Eigen::Vector3d(40, 50, 60));
    EXPECT_EQ(log.columns[1].time, 0);
    EXPECT_EQ(log.columns[1].axes, (std::array<int, 3>{4, 5, 6}));
  }
}

TEST(RecordedLog, TheDefaultSpecIsTheFirstFourColumns) {
  for (const auto& specs : {std::vector<std::string>{}, std::vector<std::string>{""}}) {
    const RecordedLog log = Parse(kImuLog, specs);
    ASSERT_EQ(log.series.size(), 1u);
    EXPECT_EQ(log.series[0][0], Eigen::Vector3d(1, 2, 3));
  }
}

TEST(RecordedLog, AxesMayBeInAnyOrderAndUnusedColumnsAreNotRead) {
  const RecordedLog log = Parse("0,1,2,3,ok\n1,4,5,6,lost\n", {"0,3,2,1"});
  EXPECT_EQ(log.series[0][1], Eigen::Vector3d(6, 5, 4));
}

TEST(RecordedLog, ReadsAFileAndHashesItsBytes) {
  const testing::TempDir dir = testing::FreshTempDir("recorded_log");
  std::filesystem::create_directories(dir.path());
  const std::filesystem::path path = dir / "imu.csv";
  std::ofstream(path, std::ios::binary) << kImuLog;
  const RecordedLog log = ReadRecordedLog(path, {"0,4,5,6"});
  EXPECT_EQ(log.path, path.string());
  EXPECT_EQ(log.bytes, std::string(kImuLog).size());
  EXPECT_EQ(log.sha256, FileSha256Hex(path));
  EXPECT_EQ(log.series[0][0], Eigen::Vector3d(10, 20, 30));
}

TEST(RecordedLog, AFileThatCannotBeReadIsAConfigError) {
  const testing::TempDir dir = testing::FreshTempDir("recorded_log_missing");
  std::filesystem::create_directories(dir.path());
  try {
    ReadRecordedLog(dir / "absent.csv", {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv: cannot read the log"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadRecordedLog(dir.path(), {}), ConfigError);  // a folder
}

TEST(RecordedLogErrors, ARowWithAnotherNumberOfFields) {
  ExpectError("t,x,y,z\n0,1,2,3\n# gap\n\n1,2,3\n", {}, 5,
              "expected 4 fields (as the header on line 1), got 3: '1,2,3'");
  ExpectError("0 1 2 3\n1 2 3 4 5\n", {}, 2, "expected 4 fields (as on line 1), got 5");
  ExpectError("0,1,2,3\n1,2,3,4,\n", {}, 2, "got 5");
}

TEST(RecordedLogErrors, AFieldThatIsNotANumberNamesItsColumnAndText) {
  ExpectError("0,1,2,3\n# c\n1,2,abc,4\n", {}, 3,
              "column 2: 'abc' is not a decimal number");
  ExpectError("t,x,y,z\n0,1,2,3\n1,2,3,4x\n", {}, 3,
              "column 3 (z): '4x' is not a decimal number");
  ExpectError("0,1,2,3\n1,2,,4\n", {}, 2, "column 2: '' is not a decimal number");
  ExpectError("0,1,2,3\n1,0x10,3,4\n", {}, 2,
              "column 1: '0x10' is hex: write the number in decimal");
  ExpectError("0,1,2,3\n1,2,3,--4\n", {}, 2, "column 3: '--4' is not a decimal number");
}

TEST(RecordedLogErrors, NanInfAndOutOfRangeAreRejected) {
  ExpectError("0,1,2,3\n1,nan,3,4\n", {}, 2, "column 1: 'nan' must be finite");
  ExpectError("0,1,2,3\n1,2,-Infinity,4\n", {}, 2,
              "column 2: '-Infinity' must be finite");
  ExpectError("0,1,2,3\ninf,2,3,4\n", {}, 2, "column 0: 'inf' must be finite");
  ExpectError("0,1,2,3\n1,2,3,1e400\n", {}, 2, "column 3: '1e400' is out of the range");
  ExpectError("0,1,2,3\n1,2,3,1e-400\n", {}, 2, "column 3: '1e-400' is out of the range");
}

TEST(RecordedLogErrors, TimeGoingBackwardsAndDuplicateTimestampsAreSeparateErrors) {
  ExpectError("t,x,y,z\n0,1,2,3\n1,1,2,3\n0.5,1,2,3\n", {}, 4,
              "column 0 (t): time '0.5' goes backwards (line 3 has 1)");
  ExpectError("0,1,2,3\n1,1,2,3\n# c\n1.0,1,2,3\n", {}, 4,
              "column 0: duplicate timestamp '1.0' (line 2 has the same time)");
}

TEST(RecordedLogErrors, BadColumnSpecsAtTheLineThatSetsTheColumns) {
  ExpectError("# c\n0,1,2,3\n", {"0,1,2"}, 2,
              "column spec '0,1,2': needs 4 entries, the time column and three axes");
  ExpectError("0,1,2,3\n", {"0,,1,2"}, 1, "an entry is empty");
  ExpectError("0,1,2,3\n", {"0,1,-2,3"}, 1,
              "'-2' is neither a column index (0, 1, ...) nor a header name");
  ExpectError("0,1,2,3\n", {"0,1,1,2"}, 1, "column 1 is named twice");
  ExpectError(kImuLog, {"time,ax,ay,az", "ax,gx,gy,gz"}, 1,
              "the column specs name different time columns (0 and 1)");
}

// Two sensors never read one column (an IMU's accelerometer columns given as its
// gyroscope's): by index or by name, any axis of one in the other.
TEST(RecordedLogErrors, ColumnSpecsSharingAnAxisAreRefusedNamingBoth) {
  ExpectError(kImuLog, {"0,1,2,3", "0,1,2,3"}, 1,
              "column spec 1 '0,1,2,3' and column spec 2 '0,1,2,3' share column 1 (ax): "
              "each sensor reads its own three columns");
  ExpectError(kImuLog, {"time,ax,ay,az", "time,gx,gy,az"}, 1, "share column 3 (az)");
  ExpectError(kImuLog, {"0,4,5,6", "0,1,2,4"}, 1, "share column 4 (gx)");
}

TEST(RecordedLogErrors, AnUnknownHeaderNameOrNoHeader) {
  ExpectError("# c\nt,x,y,z\n0,1,2,3\n", {"t,x,y,w"}, 2,
              "column spec 't,x,y,w': no column 'w' in the header (t, x, y, z)");
  ExpectError("0,1,2,3\n", {"t,x,y,z"}, 1,
              "'t' is a name, but the file has no header line: use indices");
  ExpectError("t,x,x,z\n0,1,2,3\n", {"t,x,x,z"}, 1,
              "the header names 'x' more than once");
}

TEST(RecordedLogErrors, AColumnIndexOutOfRange) {
  ExpectError("0,1,2,3\n", {"0,1,2,4"}, 1,
              "column '4' is out of range: the file has 4 columns (0 to 3)");
  ExpectError("0,1,2\n", {}, 1, "column '3' is out of range: the file has 3 columns");
  ExpectError("0,1,2,3\n", {"0,1,2,99999999999999999999"}, 1,
              "column '99999999999999999999' is out of range");
}

TEST(RecordedLogErrors, NoDataRows) {
  ExpectError("", {}, 1, "the log has no data rows");
  ExpectError("# only\n\n# comments\n", {}, 3, "the log has no data rows");
  ExpectError("t,x,y,z\n# c\n", {}, 1, "the log has a header line but no data rows");
}

TEST(RecordedLogErrors, LongAndUnprintableTextIsCutAndEscaped) {
  const std::string long_field(100, 'a');
  const std::string message = ErrorOf("0,1,2,3\n1,2,3," + long_field + "\n");
  EXPECT_NE(message.find("'" + std::string(40, 'a') + "...'"), std::string::npos)
      << message;
  EXPECT_EQ(message.find(std::string(41, 'a')), std::string::npos) << message;
  ExpectError(std::string("0,1,2,3\n1,2,3,\x01\xFF\n"), {}, 2,
              "column 3: '\\x01\\xff' is not a decimal number");
}

// The limit on lines is checked before a row is parsed: one data row and blank
// lines up to kMaxLogLines line ends is read; one line end more is refused.
TEST(RecordedLogErrors, MoreLinesThanTheLimitAreRefusedBeforeTheRowsAreRead) {
  std::string text = "0,1,2,3\n" + std::string(kMaxLogLines - 1, '\n');
  EXPECT_EQ(Parse(text, {}).t.size(), 1u);
  text += '\n';
  const std::string message = ErrorOf(text);
  EXPECT_EQ(
      message.rfind("log.csv: more than 10000000 lines, the most a log may have", 0), 0u)
      << message;
}

// A lone CR ends a line as LF and CRLF do (a logger of the old Mac convention): the
// rows are all read, with the file's line numbers, whatever mix of ends.
TEST(RecordedLog, CrOnlyAndMixedLineEndsAreRead) {
  std::string text = "t,x,y,z\r";
  for (int k = 0; k < 32800; ++k) text += std::to_string(k) + ",1,2,3\r";
  const RecordedLog log = Parse(text);
  ASSERT_EQ(log.t.size(), 32800u);
  EXPECT_EQ(log.line.back(), 32801);
  const RecordedLog mixed = Parse("t x y z\r\n0 1 2 3\r1 1 2 3\n2 1 2 3\r\n3 1 2 3");
  EXPECT_EQ(mixed.t, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(mixed.line, (std::vector<int>{2, 3, 4, 5}));
}

// A separator the reader does not take ('|'), on the first line: the one the file
// seems to use is named ( ';' is one it takes: recorded_log_formats_test.cc).
TEST(RecordedLogErrors, AnotherSeparatorIsNamed) {
  ExpectError("0|1|2|3\n", {}, 1,
              "the file seems to use '|' between fields; fields are separated by a comma "
              "or by spaces and tabs");
  ExpectError("t|x|y|z\n0|1|2|3\n", {}, 1, "the file seems to use '|'");
}

// A header that is not one (a trailing or doubled comma, a name with '-') says so
// beside the number it could not read; a NUL in it is binary data.
TEST(RecordedLogErrors, AHeaderThatIsNotOneSaysWhy) {
  ExpectError("t,ax,ay,az,\n0,1,2,3,\n", {}, 1,
              "'t' is not a decimal number; if line 1 is a header, every field must be a "
              "name [A-Za-z_][A-Za-z0-9_]*: field 4 is empty (a trailing or doubled "
              "comma?)");
  ExpectError("t,,ax,ay\n0,1,2,3\n", {}, 1, "field 1 is empty");
  ExpectError("time,acc-x,acc-y,acc-z\n0,1,2,3\n", {}, 1, "field 1 'acc-x' is not");
  ExpectError("0,1,2,3,\n0,1,2,3\n", {}, 2, "expected 5 fields");  // no names: no hint
  EXPECT_EQ(ErrorOf(std::string("t,ax,ay\0,az\n0,1,2,3\n", 20)),
            "log.csv: binary or NUL data (a NUL byte at byte 7, line 1): a log is text");
}

// Binary data is refused while the file is read: a sparse file of 2 GiB, a file of
// NULs, /dev/zero; a line longer than 64 KiB at its 65537th byte (the file may be far
// longer).
TEST(RecordedLogErrors, BinaryDataAndHugeLinesAreRefusedWhileReading) {
  const testing::TempDir dir = testing::FreshTempDir("recorded_log_binary");
  const std::filesystem::path sparse = testing::SparseFile(dir / "sparse.csv");
  std::ofstream(dir / "nuls.csv", std::ios::binary) << std::string(70000, '\0');
  std::ofstream(dir / "long.csv", std::ios::binary) << "0,1,2,3\n"
                                                    << std::string(1 << 20, '1');
  for (const std::filesystem::path& path :
       {sparse, dir / "nuls.csv", std::filesystem::path("/dev/zero")}) {
    if (!std::filesystem::exists(path)) continue;
    EXPECT_EQ(ErrorOfFile(path), path.string() +
                                     ": binary or NUL data (a NUL byte at "
                                     "byte 0, line 1): a log is text");
  }
  EXPECT_EQ(ErrorOfFile(dir / "long.csv"),
            (dir / "long.csv").string() +
                ": line 2 is longer than 65536 bytes, the most a line of a log may have");
  EXPECT_NE(ErrorOf(std::string("0,1,2,3\n") + std::string(70000, '1'))
                .find("line 2 is longer"),
            std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments
