// SPDX-License-Identifier: BSD-3-Clause
// Interruption for real: the mpcal binary as a child process, killed with SIGKILL
// (no chance to clean up) or stopped with SIGINT the moment its first checkpoint
// appears, then resumed; the outputs must be the bytes of an uninterrupted run. The
// signal comes right after the first of 39 blocks (about 0.1 s into a run of a
// second or more), so the run cannot have finished; the resume logic at any point of
// every study kind is tested in process, without timing, in
// tests/experiments/studies/point_runner_test.cc.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"
#include "tests/under_asan.h"

extern char** environ;

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfig =
    std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/table1.yaml";

// Raw noise makes a trial ~1 ms, so 3000 trials (39 blocks of 78) run for a second or
// two: long enough to be interrupted between checkpoints written every 0.05 s. Under
// AddressSanitizer a trial is ~20 ms: 1000 trials (13 blocks, ~1 s each) run ~10 s,
// still interrupted between checkpoints, instead of ~a minute a run.
#ifdef MPCAL_UNDER_ASAN
constexpr char kTrials[] = "1000";
#else
constexpr char kTrials[] = "3000";
#endif

std::vector<std::string> RunArgs(const fs::path& out) {
  return {MPCAL_BINARY,
          "run",
          kConfig,
          "--out",
          out.string(),
          "--trials",
          kTrials,
          "--set",
          "noise_generation=raw",
          "--write-trials",
          "--threads",
          "2",
          "--no-progress",
          "--checkpoint-interval",
          "0.05"};
}

pid_t Spawn(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

int RunChild(std::vector<std::string> args) { return Wait(Spawn(std::move(args))); }

// The run's arguments with checkpoints far apart (none before the end).
std::vector<std::string> WithoutCheckpoints(std::vector<std::string> args) {
  const auto flag = std::find(args.begin(), args.end(), "--checkpoint-interval");
  *(flag + 1) = "86400";
  return args;
}

// Waits until the child has written a checkpoint, then `extra` longer.
void WaitForCheckpoint(const fs::path& dir, std::chrono::milliseconds extra) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(dir / "checkpoint.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(extra);
}

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new fs::path(FreshTempDir("resume_reference"));
    ASSERT_EQ(RunChild(RunArgs(*reference_)), 0);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*reference_);
    delete reference_;
  }
  // Interrupts a run with `signal` after `delay`, resumes it and compares.
  void InterruptAndResume(int signal, std::chrono::milliseconds delay,
                          int expected_exit) {
    std::ostringstream name;
    name << "resume_run" << signal << '_' << delay.count();
    const TempDir dir = FreshTempDir(name.str());
    const pid_t child = Spawn(RunArgs(dir));
    ASSERT_GT(child, 0);
    WaitForCheckpoint(dir, delay);
    kill(child, signal);
    ASSERT_EQ(Wait(child), expected_exit);
    ASSERT_TRUE(fs::exists(dir / "checkpoint.json"))
        << "the run finished before the signal";
    std::vector<std::string> resume = RunArgs(dir);
    resume.push_back("--resume");
    ASSERT_EQ(RunChild(resume), 0);
    EXPECT_EQ(ReadFile(dir / "summary.csv"), ReadFile(*reference_ / "summary.csv"));
    EXPECT_EQ(ReadFile(dir / "trials.csv"), ReadFile(*reference_ / "trials.csv"));
    EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
  }
  static fs::path* reference_;
};
fs::path* Resume::reference_ = nullptr;

TEST_F(Resume, AfterSigkillRightAfterTheFirstCheckpoint) {
  InterruptAndResume(SIGKILL, std::chrono::milliseconds(0), 128 + SIGKILL);
}

TEST_F(Resume, AfterSigintWhichExits130) {
  InterruptAndResume(SIGINT, std::chrono::milliseconds(0), 130);
}

TEST_F(Resume, WithoutACheckpointIsAUsageError) {
  const TempDir dir = FreshTempDir("resume_none");
  std::vector<std::string> resume = RunArgs(dir);
  resume.push_back("--resume");
  EXPECT_EQ(RunChild(resume), 2);
  EXPECT_FALSE(fs::exists(dir / "summary.csv"));
}

// A full disk as trials.csv grows, before any checkpoint (simulated by a file-size
// limit a quarter of the finished trials.csv): the run stops at once with the
// system's reason and exit 1, writes the summary and report of the trials done, and
// leaves no partial file filling the disk and no checkpoint to resume.
TEST_F(Resume, AFullDiskBeforeAnyCheckpointKeepsTheSummaryAndFreesTheSpace) {
  const TempDir dir = FreshTempDir("resume_full_fresh");
  const fs::path err = dir.path().string() + ".stderr";
  const auto limit = fs::file_size(*reference_ / "trials.csv") / 4;
  ASSERT_EQ(RunWithLimit(WithoutCheckpoints(RunArgs(dir)), RLIMIT_FSIZE, limit, err), 1);
  const std::string message = ReadFile(err);
  fs::remove(err);
  EXPECT_NE(message.find("trials.csv.partial': File too large"), std::string::npos)
      << message;
  EXPECT_NE(message.find("run the same command again"), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(dir / "summary.csv"));
  EXPECT_NE(ReadFile(dir / "report.md").find("a write failed"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "trials.csv.partial"));
  EXPECT_FALSE(fs::exists(dir / "trials.csv"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
}

// A full disk during a resumed run (the limit halfway between the interrupted run's
// trials.csv.partial and the finished file's length): the checkpoint it resumed
// stays, the partial file is cut back to the length that checkpoint records, and a
// --resume once there is space finishes with the bytes of an uninterrupted run.
TEST_F(Resume, AFullDiskDuringAResumeKeepsItsCheckpointAndFinishesToTheSameBytes) {
  const TempDir dir = FreshTempDir("resume_full_resumed");
  const pid_t child = Spawn(RunArgs(dir));
  ASSERT_GT(child, 0);
  WaitForCheckpoint(dir, std::chrono::milliseconds(0));
  kill(child, SIGINT);
  ASSERT_EQ(Wait(child), 130);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.json"))
      << "the run finished before the signal";
  const std::string checkpoint = ReadFile(dir / "checkpoint.json");
  const auto partial = fs::file_size(dir / "trials.csv.partial");
  const auto limit = (partial + fs::file_size(*reference_ / "trials.csv")) / 2;
  std::vector<std::string> resume = WithoutCheckpoints(RunArgs(dir));
  resume.push_back("--resume");
  const fs::path err = dir.path().string() + ".stderr";
  ASSERT_EQ(RunWithLimit(resume, RLIMIT_FSIZE, limit, err), 1);
  const std::string message = ReadFile(err);
  fs::remove(err);
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  EXPECT_NE(message.find("continue with the same command and --resume"),
            std::string::npos)
      << message;
  EXPECT_EQ(ReadFile(dir / "checkpoint.json"), checkpoint);
  EXPECT_EQ(fs::file_size(dir / "trials.csv.partial"), partial);
  ASSERT_EQ(RunChild(resume), 0);
  EXPECT_EQ(ReadFile(dir / "summary.csv"), ReadFile(*reference_ / "summary.csv"));
  EXPECT_EQ(ReadFile(dir / "trials.csv"), ReadFile(*reference_ / "trials.csv"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
}

// The largest run a study may ask for, in the largest blocks: a stop comes inside the
// first block (trials.csv.partial appears as the engine starts), which is given up at
// the next trial; the run checkpoints and exits 130 on SIGINT and SIGTERM alike. A
// block larger than the largest is refused before anything starts.
TEST_F(Resume, TheLargestRunInTheLargestBlocksStopsOnASignal) {
  for (const int signal : {SIGINT, SIGTERM}) {
    const TempDir dir = FreshTempDir("resume_largest" + std::to_string(signal));
    std::vector<std::string> args = {
        MPCAL_BINARY,   "run",       kConfig,      "--out",
        dir.string(),   "--trials",  "4294967296", "--block-size",
        "65536",        "--threads", "2",          "--write-trials",
        "--no-progress"};
    const pid_t child = Spawn(args);
    ASSERT_GT(child, 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!fs::exists(dir / "trials.csv.partial") &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(child, signal);
    EXPECT_EQ(Wait(child), 130) << "signal " << signal;
    EXPECT_TRUE(fs::exists(dir / "checkpoint.json")) << "signal " << signal;
    EXPECT_FALSE(fs::exists(dir / "trials.csv")) << "signal " << signal;
  }
  const TempDir dir = FreshTempDir("resume_block_too_large");
  std::vector<std::string> args = RunArgs(dir);
  args.insert(args.end(), {"--block-size", "65537"});
  EXPECT_EQ(RunChild(args), 2);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
}

}  // namespace
}  // namespace mpcal::experiments::testing
