// SPDX-License-Identifier: BSD-3-Clause
// Text read under limits: each limit refuses what is beyond it and takes what is
// within, whole or in pieces; NUL bytes (binary data, sparse or zero-filled files,
// /dev/zero) are refused at the first piece, without reading the rest.
#include "estimators/base/text_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "estimators/base/config_error.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

constexpr TextLimits kSmall{.max_bytes = 100,
                            .max_lines = 4,
                            .max_line_bytes = 10,
                            .lines_advice = " (split it)"};

std::string CheckError(std::string_view text, std::size_t piece) {
  try {
    TextCheck check(kSmall, "in.txt", "log");
    for (std::size_t at = 0; at < text.size(); at += piece) {
      check.Feed(text.substr(at, piece));
    }
    check.Finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Every answer is the same whole and in pieces of 1 and 3 bytes (a CRLF split).
void ExpectCheck(std::string_view text, const std::string& error) {
  for (const std::size_t piece : {text.size() + 1, std::size_t{1}, std::size_t{3}}) {
    EXPECT_EQ(CheckError(text, piece), error) << "pieces of " << piece;
  }
}

TEST(TextCheck, LfCrlfAndCrEachEndOneLine) {
  ExpectCheck("a\nb\r\nc\rd", "");
  ExpectCheck("a\nb\r\nc\rd\n", "");
  ExpectCheck("\r\n\r\n\r\n\r\n", "");
  ExpectCheck("a\nb\r\nc\rd\ne",
              "in.txt: more than 4 lines, the most a log may have (split it)");
  ExpectCheck("\r\r\r\r\r",
              "in.txt: more than 4 lines, the most a log may have (split it)");
}

TEST(TextCheck, ALongLineIsRefusedOnItsFirstByteTooMany) {
  ExpectCheck("0123456789\n0123456789", "");
  ExpectCheck(
      "0123456789\n01234567890",
      "in.txt: line 2 is longer than 10 bytes, the most a line of a log may have");
  ExpectCheck("01234567890\r",
              "in.txt: line 1 is longer than 10 bytes, the most a line "
              "of a log may have");
}

TEST(TextCheck, NulBytesAreBinaryDataWithTheirPlace) {
  ExpectCheck(std::string("ab\ncd\0e", 7),
              "in.txt: binary or NUL data (a NUL byte at byte 5, line 2): a log is text");
  ExpectCheck(std::string(1, '\0'),
              "in.txt: binary or NUL data (a NUL byte at byte 0, line 1): a log is text");
}

TEST(TextCheck, MoreBytesThanTheLimitAreRefused) {
  const TextLimits wide{
      .max_bytes = 8, .max_lines = 100, .max_line_bytes = 100, .lines_advice = {}};
  EXPECT_NO_THROW(CheckText("12345678", wide, "in.txt", "log"));
  try {
    CheckText("123456789", wide, "in.txt", "log");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "in.txt: more than 8 bytes, the most a log may have");
  }
}

std::string ReadError(const fs::path& path, const TextLimits& limits) {
  try {
    ReadTextFile(path, "log", limits);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A sparse file of 2 GiB (no disk used), a file of NULs and /dev/zero: refused at the
// first piece as binary; a text file beyond the byte limit is refused.
TEST(ReadTextFile, SparseZeroFilledAndEndlessFilesAreRefusedAsBinary) {
  const TempDir dir = FreshTempDir("text_file_binary");
  fs::create_directories(dir.path());
  const TextLimits limits{.max_bytes = std::uintmax_t{1} << 30,
                          .max_lines = 1000,
                          .max_line_bytes = 1000,
                          .lines_advice = {}};
  std::ofstream(dir / "sparse.csv").close();
  fs::resize_file(dir / "sparse.csv", std::uintmax_t{2} << 30);
  std::ofstream(dir / "nuls.csv") << std::string(5000, '\0');
  std::ofstream(dir / "late_nul.csv") << "t,x\n1,2\n" << '\0';
  const std::string binary = "binary or NUL data (a NUL byte at byte 0, line 1): a log";
  EXPECT_EQ(ReadError(dir / "sparse.csv", limits),
            (dir / "sparse.csv").string() + ": " + binary + " is text");
  EXPECT_EQ(ReadError(dir / "nuls.csv", limits),
            (dir / "nuls.csv").string() + ": " + binary + " is text");
  EXPECT_NE(ReadError(dir / "late_nul.csv", limits).find("at byte 8, line 3"),
            std::string::npos);
  if (fs::exists("/dev/zero")) {
    EXPECT_EQ(ReadError("/dev/zero", limits), "/dev/zero: " + binary + " is text");
  }
  std::ofstream(dir / "large.csv") << std::string(2000, '\n');
  EXPECT_EQ(
      ReadError(dir / "large.csv", {.max_bytes = 1000,
                                    .max_lines = 5000,
                                    .max_line_bytes = 10,
                                    .lines_advice = {}}),
      (dir / "large.csv").string() + ": more than 1000 bytes, the most a log may have");
}

TEST(ReadTextFile, ReadsTheBytesAndNamesAFolderOrAMissingFile) {
  const TempDir dir = FreshTempDir("text_file_read");
  fs::create_directories(dir.path());
  const std::string text = "t,x\r\n1,2\r3,4\n";
  std::ofstream(dir / "log.csv", std::ios::binary) << text;
  EXPECT_EQ(ReadTextFile(dir / "log.csv", "log", kSmall), text);
  EXPECT_EQ(ReadError(dir, kSmall), dir.string() + ": cannot read the log (a folder)");
  EXPECT_NE(
      ReadError(dir / "absent.csv", kSmall).find("absent.csv: cannot read the log ("),
      std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments::testing
