// SPDX-License-Identifier: BSD-3-Clause
// The output folder every command shares: only mpcal's recorded files are replaced
// or removed, no output is an input however it is spelled, one process at a time.
#include "experiments/output/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/digest.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using Names = std::vector<std::string>;

// The message of the ConfigError `f` throws, or "" when it throws none.
template <typename F>
std::string Refusal(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFolder, AUsersFileIsRefusedAndKept) {
  const TempDir dir = FreshTempDir("folder_user");
  EnsureDirectory(dir);
  for (const char* name : {"trials.csv", "summary.csv"}) {
    std::ofstream(dir / name) << "the user's own\n";
  }
  OutputFolder folder(dir, {});
  const std::string message = Refusal([&] { folder.Claim(Names{"trials.csv"}); });
  EXPECT_NE(message.find((dir / "trials.csv").string()), std::string::npos) << message;
  EXPECT_NE(message.find("no manifest.json"), std::string::npos) << message;
  EXPECT_EQ(ReadFile(dir / "trials.csv"), "the user's own\n");
  EXPECT_EQ(ReadFile(dir / "summary.csv"), "the user's own\n");
}

// What one command recorded, a second removes; a file changed since is refused; the
// record keeps another command's files while they are as recorded.
TEST(OutputFolder, OnlyRecordedFilesAsRecordedAreRemoved) {
  const TempDir dir = FreshTempDir("folder_record");
  {
    OutputFolder folder(dir, {});
    folder.Claim(Names{"summary.csv", "report.md", "run.json"});
    WriteFileAtomically(dir / "summary.csv", "a\n");
    WriteFileAtomically(dir / "report.md", "# r\n");
    WriteFileAtomically(dir / "run.json", "{}\n");  // varies: recorded without digest
    folder.Commit();
  }
  {
    OutputFolder other(dir, {});
    other.Claim(Names{"crlb.csv"});
    WriteFileAtomically(dir / "crlb.csv", "c\n");
    other.Commit();
  }
  const nlohmann::json manifest = nlohmann::json::parse(ReadFile(dir / "manifest.json"));
  EXPECT_EQ(manifest["outputs"]["summary.csv"], Sha256Hex("a\n"));
  EXPECT_EQ(manifest["outputs"]["crlb.csv"], Sha256Hex("c\n"));
  EXPECT_TRUE(manifest["outputs"]["run.json"].is_null());
  WriteFileAtomically(dir / "report.md", "# edited by hand\n");
  WriteFileAtomically(dir / "run.json", "{\"other\": 1}\n");
  OutputFolder again(dir, {});
  const std::string message = Refusal([&] { again.Claim(Names{"report.md"}); });
  EXPECT_NE(message.find("changed since mpcal wrote it"), std::string::npos) << message;
  again.Claim(Names{"summary.csv", "run.json", "absent.csv"});
  const Names removed = again.RemoveClaimed();
  EXPECT_EQ(removed, (Names{"run.json", "summary.csv"}));
  EXPECT_EQ(ReadFile(dir / "report.md"), "# edited by hand\n");
  EXPECT_EQ(ReadFile(dir / "crlb.csv"), "c\n");
}

TEST(OutputFolder, AManifestMpcalDidNotWriteIsRefused) {
  const TempDir dir = FreshTempDir("folder_manifest");
  EnsureDirectory(dir);
  for (const char* text : {"not json", "[1, 2]", "{\"theirs\": true}"}) {
    std::ofstream(dir / "manifest.json") << text;
    const std::string message = Refusal([&] { OutputFolder folder(dir, {}); });
    EXPECT_NE(message.find("is not a manifest mpcal wrote"), std::string::npos)
        << text << ": " << message;
    EXPECT_FALSE(fs::exists(dir / kFolderLockFileName)) << text;
  }
}

// An output that is an input, however either is spelled, is refused naming both.
TEST(OutputFolder, AnOutputThatIsAnInputIsRefusedInEverySpelling) {
  const TempDir dir = FreshTempDir("folder_inputs");
  EnsureDirectory(dir / "sub");
  WriteFileAtomically(dir / "positions.csv", "x,y,z\n1,0,0\n");
  fs::create_symlink(dir / "positions.csv", dir / "sub" / "linked.csv");
  fs::create_hard_link(dir / "positions.csv", dir / "sub" / "hard.csv");
  const std::vector<fs::path> spellings = {
      dir / "positions.csv", dir / "sub" / ".." / "positions.csv",
      dir / "sub" / "linked.csv", dir / "sub" / "hard.csv",
      fs::relative(dir / "positions.csv")};
  for (const fs::path& input : spellings) {
    OutputFolder folder(dir, {input});
    const std::string message = Refusal([&] { folder.Claim(Names{"positions.csv"}); });
    EXPECT_NE(message.find("is the input '" + input.string() + "'"), std::string::npos)
        << message;
    EXPECT_NE(message.find((dir / "positions.csv").string()), std::string::npos);
  }
  EXPECT_EQ(ReadFile(dir / "positions.csv"), "x,y,z\n1,0,0\n");
  // A file of the same bytes elsewhere is another file.
  const fs::path other = dir / "sub" / "other.csv";
  WriteFileAtomically(other, "x,y,z\n1,0,0\n");
  OutputFolder folder(dir, {other});
  EXPECT_EQ(Refusal([&] { folder.Claim(Names{"positions.csv"}); }).find("is the input"),
            std::string::npos);
}

// A second process on a folder in use is refused naming the holder's pid (a second
// open file description in this process stands for it); the lock file goes on exit;
// one a killed process left (no lock held) is taken over.
TEST(OutputFolder, TheLockRefusesASecondWriterAndIsTakenOverWhenStale) {
  const TempDir dir = FreshTempDir("folder_lock");
  {
    OutputFolder first(dir, {});
    EXPECT_EQ(ReadFile(dir / kFolderLockFileName), std::to_string(::getpid()));
    const std::string message = Refusal([&] { OutputFolder second(dir, {}); });
    EXPECT_NE(message.find("in use by another mpcal process (pid " +
                           std::to_string(::getpid()) + ")"),
              std::string::npos)
        << message;
  }
  EXPECT_FALSE(fs::exists(dir / kFolderLockFileName));
  std::ofstream(dir / kFolderLockFileName) << "999999999";  // a process that ended
  {
    OutputFolder taken(dir, {});
    EXPECT_EQ(ReadFile(dir / kFolderLockFileName), std::to_string(::getpid()));
  }
  EXPECT_FALSE(fs::exists(dir / kFolderLockFileName));
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));  // nothing claimed, nothing recorded
}

TEST(OutputFolder, ASpecialFileWithSiblingsIsRefused) {
  EXPECT_NE(Refusal([] {
              RefuseSpecialFileWithSiblings("/dev/null", "the truth");
            }).find("is not a regular file"),
            std::string::npos);
  const TempDir dir = FreshTempDir("folder_special");
  EXPECT_EQ(Refusal([&] { RefuseSpecialFileWithSiblings(dir / "log.csv", "x"); }), "");
}

}  // namespace
}  // namespace mpcal::experiments::testing
