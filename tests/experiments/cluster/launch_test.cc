// SPDX-License-Identifier: BSD-3-Clause
// The launcher's environment (cluster/cluster.h): the ranks it started, and `mpcal`,
// built without MPI (mpcal::cluster_alone), refusing to run as one of several.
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
