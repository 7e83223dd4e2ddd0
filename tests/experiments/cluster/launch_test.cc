// SPDX-License-Identifier: BSD-3-Clause
// The launcher's environment (cluster/cluster.h): the ranks it started, the test hooks of
// a worker rank's faults, and `mpcal`, built without MPI (mpcal::cluster_alone), refusing
// to run as one of several.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/cluster/cluster.h"

namespace mpcal::experiments {
namespace {

// Sets an environment variable for the scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~ScopedEnv() { unsetenv(name_); }

 private:
  const char* name_;
};

TEST(LaunchedRanks, ReadsTheLaunchersEnvironment) {
  EXPECT_EQ(LaunchedRanks(), 1);
  {
    const ScopedEnv env("OMPI_COMM_WORLD_SIZE", "4");
    EXPECT_EQ(LaunchedRanks(), 4);
  }
  {
    const ScopedEnv env("PMI_SIZE", "12");
    EXPECT_EQ(LaunchedRanks(), 12);
  }
  const ScopedEnv env("PMI_SIZE", "twelve");
  EXPECT_EQ(LaunchedRanks(), 1);
}

TEST(TestFaults, NoneWithoutTheHooks) {
  const TestFaults faults = TestFaultsFromEnvironment();
  EXPECT_EQ(faults.fail_rank, -1);
  EXPECT_EQ(faults.exit_rank, -1);
}

TEST(TestFaults, ReadsARankAndABlock) {
  const ScopedEnv fail("MPCAL_TEST_FAIL_BLOCK", "2:17");
  const ScopedEnv exit("MPCAL_TEST_EXIT_BEFORE_JOIN", "3");
  const TestFaults faults = TestFaultsFromEnvironment();
  EXPECT_EQ(faults.fail_rank, 2);
  EXPECT_EQ(faults.fail_from_block, 17);
  EXPECT_EQ(faults.exit_rank, 3);
}

// The message names the variable and its value.
void ExpectRefused(const char* name, const char* value) {
  const ScopedEnv env(name, value);
  try {
    TestFaultsFromEnvironment();
    ADD_FAILURE() << name << "=" << value << " accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(std::string(name) + "='" + value + "'"), std::string::npos)
        << message;
  }
}

TEST(TestFaults, RefusesWhatIsNotARankOfAWorker) {
  for (const char* value : {"", "1", "1:", ":4", "0:4", "-1:4", "1:-4", "1:4x", "x:4",
                            "1:4:5", " 1:4", "1.5:4", "99999999999:1"}) {
    ExpectRefused("MPCAL_TEST_FAIL_BLOCK", value);
  }
  for (const char* value : {"", "0", "-2", "two", "1 ", "1:2"}) {
    ExpectRefused("MPCAL_TEST_EXIT_BEFORE_JOIN", value);
  }
}

TEST(JoinMpiJob, RunsAloneOutsideALauncher) { EXPECT_EQ(JoinMpiJob(), nullptr); }

TEST(JoinMpiJob, WithoutMpiRefusesToBeOneOfSeveralRanks) {
  const ScopedEnv env("OMPI_COMM_WORLD_SIZE", "3");
  try {
    JoinMpiJob();
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("built without MPI"), std::string::npos) << message;
    EXPECT_NE(message.find("one of 3 ranks"), std::string::npos) << message;
    EXPECT_NE(message.find("--shard"), std::string::npos) << message;
    EXPECT_NE(message.find("Launch mpcal-mpi"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace mpcal::experiments
