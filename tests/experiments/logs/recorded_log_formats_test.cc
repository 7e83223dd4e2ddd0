// SPDX-License-Identifier: BSD-3-Clause
// The forms of a log the one reader takes beyond comma-separated seconds
// (experiments/logs/recorded_log.h): EuRoC's header comment with units, quoted
// header fields, ';' and tab separators, comments and CRLF; the time units; and what
// each refusal says.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {
namespace {

RecordedLog Parse(const std::string& text, const std::vector<std::string>& specs = {},
                  std::optional<TimeUnit> unit = std::nullopt) {
  return ParseRecordedLog(text, "log.csv", specs,
                          {.unit = unit, .sample_rate_hz = std::nullopt});
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& specs = {},
                    std::optional<TimeUnit> unit = std::nullopt) {
  try {
    Parse(text, specs, unit);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const std::string& text, const std::string& fragment,
                 const std::vector<std::string>& specs = {},
                 std::optional<TimeUnit> unit = std::nullopt) {
  const std::string message = ErrorOf(text, specs, unit);
  EXPECT_NE(message.find(fragment), std::string::npos)
      << "want '" << fragment << "' in: " << message;
}

constexpr char kEurocHeader[] =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";

// EuRoC's first rows, as its imu0/data.csv has them (200 Hz, ns since the epoch).
std::string EurocLog(const std::string& end = "\n") {
  return std::string(kEurocHeader) + end +
         "1403636579758555392,-0.099134701513277898,0.14730578886832138,"
         "0.02722713633111154,8.1476917083333333,-0.37592158333333331,"
         "-2.4026292499999999" +
         end +
         "1403636579763555584,-0.099134701513277898,0.14032447186034408,"
         "0.029321531433504733,8.033280791666666,-0.40861041666666664,"
         "-2.4026292499999999" +
         end +
         "1403636579768555520,-0.098436569812480182,0.12775810124598494,"
         "0.037699111843077518,7.8861810416666662,-0.50668691666666666,"
         "-2.4353180833333332" +
         end;
}

// The header comment names the columns and their units; the time is read in its ns,
// to seconds within the double's resolution at 1.4e9 s (2.4e-7 s) plus that of the
// ns value itself (256 ns): periods of 5 ms to 1e-6 s.
TEST(RecordedLogFormats, EurocsHeaderCommentNamesColumnsAndUnits) {
  for (const std::string end : {"\n", "\r\n"}) {
    const RecordedLog log =
        Parse(EurocLog(end), {"timestamp,a_RS_S_x,a_RS_S_y,a_RS_S_z"});
    EXPECT_TRUE(log.header_in_comment);
    ASSERT_EQ(log.header.size(), 7u);
    EXPECT_EQ(log.header[1], "w_RS_S_x");
    EXPECT_EQ(log.units[0], "ns");
    EXPECT_EQ(log.units[1], "rad s^-1");
    EXPECT_EQ(log.units[6], "m s^-2");
    EXPECT_EQ(log.columns[0].axes, (std::array<int, 3>{4, 5, 6}));
    EXPECT_EQ(log.time_unit.unit, TimeUnit::kNanoseconds);
    EXPECT_EQ(log.time_unit.origin, TimeUnitOrigin::kHeader);
    ASSERT_EQ(log.t.size(), 3u);
    EXPECT_NEAR(log.t[0], 1403636579.758555392, 1e-6);
    EXPECT_NEAR(log.t[1] - log.t[0], 5.000192e-3, 1e-6);
    EXPECT_EQ(log.series[0][0], Eigen::Vector3d(8.1476917083333333, -0.37592158333333331,
                                                -2.4026292499999999));
    EXPECT_EQ(log.line, (std::vector<int>{2, 3, 4}));
  }
}

// Without the header's [ns] the same period, 5e6 in the column's numbers, is detected
// as ns: no other unit makes it a plausible IMU rate.
TEST(RecordedLogFormats, NanosecondsAreDetectedWithoutAUnit) {
  std::string text = EurocLog();
  text.erase(0, text.find('\n') + 1);  // no header comment
  const RecordedLog log = Parse(text);
  EXPECT_EQ(log.time_unit.unit, TimeUnit::kNanoseconds);
  EXPECT_EQ(log.time_unit.origin, TimeUnitOrigin::kDetected);
  EXPECT_TRUE(log.header.empty());
}

// The median period picks the unit: 100 Hz in s, ms and us; 2 kHz in us; 1 kHz in
// integer ms; 8 kHz in s (above the band of the units below, still plausible).
TEST(RecordedLogFormats, TheMedianPeriodPicksTheTimeUnit) {
  struct Case {
    double step;
    TimeUnit unit;
  };
  for (const Case c :
       {Case{0.01, TimeUnit::kSeconds}, Case{10, TimeUnit::kMilliseconds},
        Case{1e4, TimeUnit::kMicroseconds}, Case{500, TimeUnit::kMicroseconds},
        Case{1, TimeUnit::kSeconds}, Case{1.25e-4, TimeUnit::kSeconds},
        Case{5e6, TimeUnit::kNanoseconds}}) {
    std::string text;
    for (int k = 0; k < 5; ++k) text += std::to_string(1000 + k * c.step) + ",1,2,3\n";
    const RecordedLog log = Parse(text);
    EXPECT_EQ(log.time_unit.unit, c.unit) << c.step;
    EXPECT_NEAR((log.t[1] - log.t[0]) / SecondsPerUnit(c.unit), c.step, 1e-6 * c.step);
  }
  // Given, it holds (1 in ms: 1 kHz), and says so.
  const RecordedLog given = Parse("0,1,2,3\n1,1,2,3\n", {}, TimeUnit::kMilliseconds);
  EXPECT_EQ(given.time_unit.origin, TimeUnitOrigin::kGiven);
  EXPECT_DOUBLE_EQ(given.t[1], 1e-3);
}

// A period no unit makes a plausible rate, a given or declared unit that makes it
// implausible, and a header unit of the time column that is none of time are refused,
// naming --time-unit (today's EuRoC file with --time-unit s: 2e-7 Hz).
TEST(RecordedLogFormats, AnImplausibleRateNamesTheTimeUnitFlag) {
  ExpectError("0,1,2,3\n1e12,1,2,3\n",
              "no time unit (s, ms, us, ns) makes it a plausible IMU rate (1 Hz to 100 "
              "kHz)");
  ExpectError("0,1,2,3\n1e12,1,2,3\n", "--time-unit s|ms|us|ns");
  std::string euroc = EurocLog();
  euroc.erase(0, euroc.find('\n') + 1);
  ExpectError(euroc, "in s (--time-unit): not a plausible IMU rate", {},
              TimeUnit::kSeconds);
  ExpectError("t [ms],x,y,z\n0,1,2,3\n0.00001,1,2,3\n", "in ms (from the header)");
  ExpectError("t [m],x,y,z\n0,1,2,3\n0.01,1,2,3\n",
              "log.csv:1: the time column 0 (t) has the unit 'm' in the header, not one "
              "of time");
}

// Quoted header fields (and quoted numbers) read as what the quotes hold; a field
// whose quote does not close is refused as what it is.
TEST(RecordedLogFormats, QuotedFieldsAreWhatTheQuotesHold) {
  const RecordedLog log =
      Parse("\"t\",\"ax [g]\",\"ay\",\"az\"\n0,1,2,3\n\"0.01\",4,5,6\n", {"t,ax,ay,az"});
  EXPECT_EQ(log.header, (std::vector<std::string>{"t", "ax", "ay", "az"}));
  EXPECT_EQ(log.units[1], "g");
  EXPECT_EQ(log.t, (std::vector<double>{0.0, 0.01}));
  ExpectError("\"t,ax,ay,az\n0,1,2,3\n", "log.csv:1: column 0: '\"t' is not");
}

// ';' between fields, when the whole file uses it; tabs; comments before and after
// the header; CRLF. All give the same log as commas.
TEST(RecordedLogFormats, SemicolonsTabsCommentsAndCrlfReadAsCommas) {
  const RecordedLog commas = Parse("t,x,y,z\n0,1.5,2,3\n0.01,4,5,6.25\n");
  for (const std::string text :
       {"t;x;y;z\n0;1.5;2;3\n0.01;4;5;6.25\n",
        "t ; x ; y ; z\n0 ; 1.5;2;3\n0.01;4;5;6.25\n",
        "t\tx\ty\tz\n0\t1.5\t2\t3\n0.01\t4\t5\t6.25\n",
        "# logger v2\r\n# 100 Hz\r\nt,x,y,z\r\n# rest\r\n0,1.5,2,3\r\n0.01,4,5,6.25 # "
        "end\r\n",
        "\"t\";\"x\";\"y\";\"z\"\r\n0;1.5;2;3\r\n0.01;4;5;6.25\r\n"}) {
    const RecordedLog log = Parse(text);
    EXPECT_EQ(log.header, commas.header) << text;
    EXPECT_EQ(log.t, commas.t) << text;
    EXPECT_EQ(log.series, commas.series) << text;
  }
  EXPECT_EQ(Parse("t;x;y;z\n0;1;2;3\n").separator, ';');
}

// A comment of plain words before the rows is a comment, not a header (it has no
// unit), and so is one with another number of fields.
TEST(RecordedLogFormats, OnlyAHeaderCommentWithUnitsIsAHeader) {
  EXPECT_TRUE(Parse("# t x y z\n0,1,2,3\n0.01,1,2,3\n").header.empty());
  EXPECT_TRUE(Parse("# t [s],x,y\n0,1,2,3\n0.01,1,2,3\n").header.empty());
  EXPECT_TRUE(Parse("# made by a logger\n0 1 2 3\n0.01 1 2 3\n").header.empty());
  const RecordedLog log =
      Parse("# an older comment\n#t [s],x,y,z\n\n0,1,2,3\n0.01,1,2,3\n");
  EXPECT_EQ(log.header, (std::vector<std::string>{"t", "x", "y", "z"}));
  EXPECT_EQ(log.time_unit.origin, TimeUnitOrigin::kHeader);
}

// A decimal comma in a ';' file says so, on any row; a ',' or ';' that is the other
// separator in a file of one says that.
TEST(RecordedLogFormats, ADecimalCommaAndMixedSeparatorsAreRefused) {
  ExpectError("t;x;y;z\n0;1,5;2;3\n", "log.csv:2: a decimal comma in '0;1,5;2;3'");
  ExpectError("0,0;1,5;2;3\n", "log.csv:1: a decimal comma");
  ExpectError("t;x;y;z\n0;1;2;3\n0.01;1;2;3\n0.02;1;2;3\n0.03;1;2;4,25\n",
              "log.csv:5: a decimal comma");
  ExpectError("t;x;y;z\n0;1;2;3\n0.01,1,2,3\n",
              "log.csv:3: ',' in '0.01,1,2,3': the file separates its fields by ';'");
  ExpectError("t,x,y,z\n0,1,2,3\n0.01;1;2;3\n",
              "log.csv:3: ';' in '0.01;1;2;3': the file separates its fields by ','");
}

// A unit in brackets that is not one (empty, nested, text after it) makes the line no
// header: its first field is then not a number, and the error says so.
TEST(RecordedLogFormats, ABadUnitIsNoHeader) {
  for (const std::string header : {"t [],x,y,z", "t [[s]],x,y,z"}) {
    EXPECT_NE(ErrorOf(header + "\n0,1,2,3\n").find("log.csv:1: column 0"),
              std::string::npos)
        << header;
  }
}

}  // namespace
}  // namespace mpcal::experiments
