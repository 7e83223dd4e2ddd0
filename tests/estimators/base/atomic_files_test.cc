// Output files are written whole through a temporary beside them, which never stays
// behind; folders are created with their parents.
#include "estimators/base/atomic_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  return names;
}

TEST(OutputFiles, AnAtomicWriteLeavesTheFileAndNoTemporary) {
  const TempDir dir = FreshTempDir("output_atomic");
  EnsureDirectory(dir / "a" / "b");
  const fs::path path = dir / "a" / "b" / "summary.csv";
  const std::string content = std::string("x,y\n1,2\n") + std::string(100000, 'z');
  WriteFileAtomically(path, content);
  EXPECT_EQ(ReadFile(path), content);
  EXPECT_EQ(Entries(dir / "a" / "b"), std::vector<std::string>{"summary.csv"});
  // Over an existing file: replaced whole, also by something shorter.
  WriteFileAtomically(path, "short\n");
  EXPECT_EQ(ReadFile(path), "short\n");
  WriteFileAtomically(path, "");
  EXPECT_EQ(ReadFile(path), "");
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(Entries(dir / "a" / "b"), std::vector<std::string>{"summary.csv"});
}

// A folder that does not exist: the temporary cannot be written, nothing is left.
TEST(OutputFiles, AWriteThatFailsNamesTheFileAndLeavesNothing) {
  const TempDir dir = FreshTempDir("output_fail");
  EnsureDirectory(dir);
  try {
    WriteFileAtomically(dir / "missing" / "summary.csv", "x\n");
    ADD_FAILURE() << "a write into a missing folder succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" +
                                         (dir / "missing" / "summary.csv").string()),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(Entries(dir).empty());
  // The target is a folder: the rename fails and the temporary is removed.
  EnsureDirectory(dir / "taken");
  try {
    WriteFileAtomically(dir / "taken", "x\n");
    ADD_FAILURE() << "a file was renamed over a folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot rename"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"taken"});
}

TEST(OutputFiles, EnsureDirectoryCreatesParentsAndNamesAFolderItCannotMake) {
  const TempDir dir = FreshTempDir("output_dirs");
  EnsureDirectory(dir / "x" / "y" / "z");
  EXPECT_TRUE(fs::is_directory(dir / "x" / "y" / "z"));
  EnsureDirectory(dir / "x");  // already there
  std::ofstream(dir / "file") << "not a folder";
  try {
    EnsureDirectory(dir / "file" / "sub");
    ADD_FAILURE() << "a folder was made under a file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create output folder '" +
                                         (dir / "file" / "sub").string() + "'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
