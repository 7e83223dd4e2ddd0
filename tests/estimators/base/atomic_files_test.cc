// SPDX-License-Identifier: BSD-3-Clause
// Output files are written whole through a temporary beside them, which never stays
// behind; folders are created with their parents.
#include "estimators/base/atomic_files.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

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

// Written in pieces: nothing at the path until Commit (an earlier file stays whole),
// and a writer given up before Commit (an exception on the way) leaves no temporary.
TEST(OutputFiles, AFileWrittenInPiecesAppearsWholeAtCommitOrNotAtAll) {
  const TempDir dir = FreshTempDir("output_pieces");
  EnsureDirectory(dir);
  const fs::path path = dir / "imu.csv";
  WriteFileAtomically(path, "earlier\n");
  {
    AtomicFileWriter writer(path);
    writer.Write("t,ax\n");
    writer.Write("0,1\n");
    EXPECT_EQ(ReadFile(path), "earlier\n");
    writer.Commit();
  }
  EXPECT_EQ(ReadFile(path), "t,ax\n0,1\n");
  {
    AtomicFileWriter abandoned(path);
    abandoned.Write("half");
  }
  EXPECT_EQ(ReadFile(path), "t,ax\n0,1\n");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"imu.csv"});
  if (fs::exists("/dev/full")) {
    AtomicFileWriter full("/dev/full");  // a device: written through, not replaced
    EXPECT_THROW(
        {
          try {
            full.Write(std::string(1 << 16, 'x'));
            full.Commit();
          } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "cannot write '/dev/full': No space left on device");
            throw;
          }
        },
        std::runtime_error);
  }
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
  // The target is a folder: refused, nothing written beside it.
  EnsureDirectory(dir / "taken");
  try {
    WriteFileAtomically(dir / "taken", "x\n");
    ADD_FAILURE() << "a file was written over a folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("it is a folder"), std::string::npos)
        << e.what();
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

// The system's reason is in the message: a missing folder, a full device.
TEST(OutputFiles, AWriteFailureCarriesTheSystemsReason) {
  const TempDir dir = FreshTempDir("output_reason");
  EnsureDirectory(dir);
  const auto message = [](const fs::path& path) {
    try {
      WriteFileAtomically(path, std::string(1 << 16, 'x'));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir / "missing" / "a.csv").find("No such file or directory"),
            std::string::npos);
  if (fs::exists("/dev/full")) {
    EXPECT_EQ(message("/dev/full"), "cannot write '/dev/full': No space left on device");
  }
}

TEST(OutputFiles, AFolderWithoutWritePermissionIsNamedWithTheReason) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into a folder without permission";
  const TempDir dir = FreshTempDir("output_permission");
  EnsureDirectory(dir / "locked");
  fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  try {
    WriteFileAtomically(dir / "locked" / "a.csv", "x\n");
    ADD_FAILURE() << "wrote into a read-only folder";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Permission denied"), std::string::npos)
        << e.what();
  }
  fs::permissions(dir / "locked", fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(dir / "locked"));
}

// A target that is not a regular file is written through, never renamed over: a
// FIFO stays a FIFO (one without a reader is refused, not waited for), /dev/null
// stays the device.
TEST(OutputFiles, ASpecialFileIsWrittenThroughNotReplaced) {
  const TempDir dir = FreshTempDir("output_special");
  EnsureDirectory(dir);
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_TRUE(IsSpecialFile(fifo));
  try {
    WriteFileAtomically(fifo, "x\n");
    ADD_FAILURE() << "a FIFO without a reader was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No such device or address"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"pipe"});
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  WriteFileAtomically(fifo, "through\n");
  char text[16] = {};
  EXPECT_EQ(::read(reader, text, sizeof text), 8);
  EXPECT_EQ(std::string(text), "through\n");
  ::close(reader);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"pipe"});
  // A symbolic link to the FIFO is followed to it.
  fs::create_symlink(fifo, dir / "link");
  EXPECT_TRUE(IsSpecialFile(dir / "link"));
  EXPECT_TRUE(IsSpecialFile("/dev/null"));
  EXPECT_FALSE(IsSpecialFile(dir / "absent"));
}

// One file however spelled: relative, with .., through a symbolic and a hard link.
TEST(OutputFiles, SameFileSeesThroughEverySpelling) {
  const TempDir dir = FreshTempDir("output_same");
  EnsureDirectory(dir / "sub");
  const fs::path file = dir / "in.csv";
  WriteFileAtomically(file, "t\n");
  fs::create_symlink(file, dir / "sub" / "soft.csv");
  fs::create_hard_link(file, dir / "hard.csv");
  EXPECT_TRUE(SameFile(file, dir / "sub" / ".." / "in.csv"));
  EXPECT_TRUE(SameFile(file, dir / "." / "in.csv"));
  EXPECT_TRUE(SameFile(dir / "sub" / "soft.csv", file));
  EXPECT_TRUE(SameFile(dir / "hard.csv", file));
  EXPECT_TRUE(SameFile(fs::relative(file), file));
  WriteFileAtomically(dir / "other.csv", "t\n");  // the same bytes, another file
  EXPECT_FALSE(SameFile(dir / "other.csv", file));
  EXPECT_FALSE(SameFile(dir / "absent.csv", file));
  EXPECT_FALSE(SameFile(dir / "absent.csv", dir / "absent.csv"));
}

}  // namespace
}  // namespace mpcal::experiments::testing
