// Without --out no command writes a file: run in an empty folder (as a user would in a
// checkout), the commands that print leave it empty, and `mpcal run` and `mpcal allan`,
// whose results are files, refuse to start (exit 2) instead of choosing a folder.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/experiments/test_files.h"

extern char** environ;

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfigs = std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/";

// The exit status of the mpcal binary with `args`, run with `dir` as its current
// folder, its output discarded.
int RunIn(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), MPCAL_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Case {
  std::vector<std::string> args;
  int status;
};

TEST(NoDefaultOut, NoCommandWritesIntoTheCurrentFolderUnasked) {
  const std::string table1 = kConfigs + "table1.yaml";
  const std::vector<Case> cases = {
      {{"crlb", table1}, 0},
      {{"fit-table", table1, "--table",
        std::string(MPCAL_SOURCE_DIR) + "/experiments/data/paper_table1.csv"},
       0},
      {{"order", kConfigs + "drift.yaml", "--random-orders", "2", "--passes", "1"}, 0},
      {{"design", "--positions", "9", "--starts", "1"}, 0},
      {{"run", table1, "--trials", "10"}, 2},
      {{"allan", table1, "--samples", "4096"}, 2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.front());
    const TempDir dir = FreshTempDir("no_default_out_" + c.args.front());
    fs::create_directories(dir);
    EXPECT_EQ(RunIn(dir, c.args), c.status);
    EXPECT_TRUE(fs::is_empty(dir));
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
