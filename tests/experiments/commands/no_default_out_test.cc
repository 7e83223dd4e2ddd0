// SPDX-License-Identifier: BSD-3-Clause
// Without --out no command writes a file: run in an empty folder (as a user would in a
// checkout), the commands that print leave it empty, and `mpcal run` and `mpcal allan`,
// whose results are files, refuse to start (exit 2) instead of choosing a folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfigs = std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/";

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
      {{"plan", table1, "--target", "accelerometer.bias<=0.5mg", "--trials", "20"}, 0},
      {{"run", table1, "--trials", "10"}, 2},
      {{"allan", table1, "--samples", "4096"}, 2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.front());
    const TempDir dir = FreshTempDir("no_default_out_" + c.args.front());
    fs::create_directories(dir);
    EXPECT_EQ(RunMpcalBinary(c.args, dir).status, c.status);
    EXPECT_TRUE(fs::is_empty(dir));
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
