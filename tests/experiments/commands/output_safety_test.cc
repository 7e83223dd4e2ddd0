// SPDX-License-Identifier: BSD-3-Clause
// No command destroys or replaces what the user owns: an output that is an input
// (however spelled) is refused naming both, a device is never renamed over, a folder
// holding the user's own files of an output's name is refused, and a folder in use by
// another process is refused naming it. The mpcal binary runs as a child process.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/experiments/commands/mpcal_binary.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kConfigs = std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/";

using Outcome = MpcalOutcome;

// The mpcal binary with `args` in the folder `cwd`: its exit status and stderr.
Outcome Mpcal(const fs::path& cwd, std::vector<std::string> args) {
  return RunMpcalBinary(std::move(args), cwd);
}

void ExpectRefused(const Outcome& o, const std::vector<std::string>& named) {
  EXPECT_EQ(o.status, 2) << o.error;
  for (const std::string& n : named) {
    EXPECT_NE(o.error.find(n), std::string::npos) << "'" << n << "' in: " << o.error;
  }
}

// A log of log_handheld.yaml and its calibration into dir/cal (without prediction).
void LogAndCalibration(const fs::path& dir) {
  fs::create_directories(dir);
  ASSERT_EQ(
      Mpcal(dir, {"simulate-log", kConfigs + "log_handheld.yaml", "--out", "imu.csv"})
          .status,
      0);
  ASSERT_EQ(
      Mpcal(dir, {"calibrate", "imu.csv", "--sensor", "accelerometer", "--units",
                  "counts", "--nominal-scale", "300", "--out", "cal", "--trials", "0"})
          .status,
      0);
}

// apply --out the log itself: the same path, ./, .., a symbolic and a hard link.
TEST(OutputSafety, ApplyRefusesToWriteOverItsLogInEverySpelling) {
  const TempDir dir = FreshTempDir("safety_apply");
  fs::create_directories(dir / "sub");
  LogAndCalibration(dir);
  const std::string log = ReadFile(dir / "imu.csv");
  fs::create_symlink(dir / "imu.csv", dir / "sub" / "soft.csv");
  fs::create_hard_link(dir / "imu.csv", dir / "sub" / "hard.csv");
  for (const std::string& out :
       std::vector<std::string>{"imu.csv", "./imu.csv", "sub/../imu.csv", "sub/soft.csv",
                                "sub/hard.csv", (dir / "imu.csv").string()}) {
    ExpectRefused(Mpcal(dir, {"apply", "cal/calibration.json", "imu.csv", "--out", out}),
                  {"'" + out + "' is the input 'imu.csv'"});
  }
  // --out the calibration itself.
  ExpectRefused(Mpcal(dir, {"apply", "cal/calibration.json", "imu.csv", "--out",
                            "cal/../cal/calibration.json"}),
                {"is the input 'cal/calibration.json'"});
  EXPECT_EQ(ReadFile(dir / "imu.csv"), log);
  EXPECT_TRUE(fs::is_symlink(dir / "sub" / "soft.csv"));
  // A device or a FIFO is written through, never renamed over.
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  const Outcome fifo =
      Mpcal(dir, {"apply", "cal/calibration.json", "imu.csv", "--out", "pipe"});
  EXPECT_EQ(fifo.status, 1);
  EXPECT_NE(fifo.error.find("No such device or address"), std::string::npos)
      << fifo.error;
  EXPECT_TRUE(fs::is_fifo(dir / "pipe"));
  EXPECT_EQ(Mpcal(dir, {"apply", "cal/calibration.json", "imu.csv", "--out", "/dev/null"})
                .status,
            0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  const Outcome full =
      Mpcal(dir, {"apply", "cal/calibration.json", "imu.csv", "--out", "/dev/full"});
  EXPECT_EQ(full.status, 1);
  EXPECT_NE(full.error.find("No space left on device"), std::string::npos) << full.error;
}

// calibrate --out the log's own folder, the log named as one of calibrate's outputs;
// --intervals and --positions files likewise.
TEST(OutputSafety, CalibrateRefusesAnOutputThatIsItsLogOrOneOfItsFiles) {
  const TempDir dir = FreshTempDir("safety_calibrate");
  LogAndCalibration(dir);
  for (const std::string name : {"norm.csv", "intervals.csv", "positions.csv"}) {
    fs::copy_file(dir / "imu.csv", dir / name, fs::copy_options::overwrite_existing);
    const std::string before = ReadFile(dir / name);
    for (const std::string out : {".", "./", "cal/.."}) {
      ExpectRefused(
          Mpcal(dir, {"calibrate", name, "--sensor", "accelerometer", "--units", "counts",
                      "--nominal-scale", "300", "--out", out, "--trials", "0"}),
          {"is the input '" + name + "'"});
    }
    EXPECT_EQ(ReadFile(dir / name), before);
  }
  fs::create_directories(dir / "own");
  std::ofstream(dir / "own" / "intervals.csv") << "t_start_s,t_end_s\n1,2\n";
  ExpectRefused(Mpcal(dir, {"calibrate", "imu.csv", "--sensor", "accelerometer",
                            "--units", "counts", "--nominal-scale", "300", "--out",
                            "own/", "--trials", "0", "--intervals", "own/intervals.csv"}),
                {"is the input 'own/intervals.csv'"});
  ExpectRefused(
      Mpcal(dir, {"calibrate", "imu.csv", "--sensor", "accelerometer", "--units",
                  "counts", "--nominal-scale", "300", "--out", "cal", "--trials", "0",
                  "--method", "mspm", "--positions", "cal/positions.csv"}),
      {"is the input 'cal/positions.csv'"});
}

// crlb, run and simulate-log with a positions CSV the study reads inside --out.
TEST(OutputSafety, StudyCommandsRefuseToWriteOverTheStudysPositionFile) {
  const TempDir dir = FreshTempDir("safety_positions");
  fs::create_directories(dir / "pc");
  const std::string csv = "x,y,z\n1,0,0\n-1,0,0\n0,1,0\n0,-1,0\n0,0,1\n0,0,-1\n";
  std::ofstream(dir / "pc" / "positions.csv") << csv;
  fs::create_symlink("pc", dir / "alias");
  const std::string table1 = kConfigs + "table1.yaml";
  for (const std::string out : {"pc", "./pc", "alias", "pc/../pc"}) {
    ExpectRefused(
        Mpcal(dir, {"crlb", table1, "--set", "positions=pc/positions.csv", "--out", out}),
        {"is the input 'pc/positions.csv'"});
  }
  ExpectRefused(
      Mpcal(dir, {"simulate-log", kConfigs + "log_handheld.yaml", "--set",
                  "positions=pc/positions.csv", "--out", "alias/positions.csv"}),
      {"is the input 'pc/positions.csv'"});
  EXPECT_EQ(ReadFile(dir / "pc" / "positions.csv"), csv);
}

// run --out . beside the user's own files of a run's names, no manifest: refused
// naming the file, nothing removed; the same for merge, crlb, fit-table and allan.
TEST(OutputSafety, FolderCommandsRefuseTheUsersOwnFiles) {
  const TempDir dir = FreshTempDir("safety_user_files");
  fs::create_directories(dir / "mine");
  const std::string table1 = kConfigs + "table1.yaml";
  for (const char* name : {"trials.csv", "slopes.csv", "criteria.csv", "crlb.csv",
                           "summary.csv", "allan.csv", "fit.json"}) {
    std::ofstream(dir / "mine" / name) << "the user's own " << name << "\n";
  }
  const fs::path mine = dir / "mine";
  ExpectRefused(Mpcal(mine, {"run", table1, "--out", ".", "--trials", "10"}),
                {"would be overwritten"});
  ExpectRefused(Mpcal(dir, {"crlb", table1, "--out", "mine"}), {"mine/crlb.csv"});
  ExpectRefused(Mpcal(dir, {"allan", table1, "--samples", "4096", "--out", "mine"}),
                {"mine/allan.csv"});
  ExpectRefused(
      Mpcal(dir, {"fit-table", table1, "--table",
                  std::string(MPCAL_SOURCE_DIR) + "/experiments/data/paper_table1.csv",
                  "--out", "mine"}),
      {"mine/fit.json"});
  ASSERT_EQ(Mpcal(dir, {"run", table1, "--out", "shard", "--trials", "10", "--shard",
                        "1/1", "--no-progress"})
                .status,
            0);
  ExpectRefused(Mpcal(dir, {"merge", "shard", "--out", "mine", "--no-progress"}),
                {"mine/summary.csv"});
  for (const char* name : {"trials.csv", "slopes.csv", "criteria.csv", "crlb.csv",
                           "summary.csv", "allan.csv", "fit.json"}) {
    EXPECT_EQ(ReadFile(dir / "mine" / name),
              "the user's own " + std::string(name) + "\n");
  }
  EXPECT_FALSE(fs::exists(dir / "mine" / ".mpcal.lock"));
  // mpcal's own files are replaced: a run twice, then crlb into it and a run again.
  ASSERT_EQ(Mpcal(dir, {"run", table1, "--out", "ours", "--trials", "10"}).status, 0);
  ASSERT_EQ(Mpcal(dir, {"crlb", table1, "--out", "ours"}).status, 0);
  const Outcome again = Mpcal(dir, {"run", table1, "--out", "ours", "--trials", "10"});
  EXPECT_EQ(again.status, 0) << again.error;
  EXPECT_NE(again.error.find("crlb.csv"), std::string::npos) << again.error;
  EXPECT_TRUE(fs::exists(dir / "ours" / "positions.csv"));  // crlb's, still recorded
  EXPECT_EQ(Mpcal(dir, {"crlb", table1, "--out", "ours"}).status, 0);
  EXPECT_FALSE(fs::exists(dir / "ours" / ".mpcal.lock"));
}

// Two logs into one folder keep their own truth; a log to a device is refused (its
// truth would go into /dev).
TEST(OutputSafety, SimulateLogNamesTheTruthAfterTheLog) {
  const TempDir dir = FreshTempDir("safety_truth");
  fs::create_directories(dir);
  const std::string study = kConfigs + "log_handheld.yaml";
  ASSERT_EQ(Mpcal(dir, {"simulate-log", study, "--out", "a.csv"}).status, 0);
  ASSERT_EQ(Mpcal(dir, {"simulate-log", study, "--out", "b.csv", "--seed", "8"}).status,
            0);
  EXPECT_TRUE(fs::exists(dir / "a.truth.json"));
  EXPECT_TRUE(fs::exists(dir / "b.truth.json"));
  EXPECT_NE(ReadFile(dir / "a.truth.json"), ReadFile(dir / "b.truth.json"));
  EXPECT_FALSE(fs::exists(dir / "truth.json"));
  ASSERT_EQ(::mkfifo((dir / "pipe.csv").c_str(), 0600), 0);
  ExpectRefused(Mpcal(dir, {"simulate-log", study, "--out", "pipe.csv"}),
                {"is not a regular file", "pipe.truth.json"});
  EXPECT_FALSE(fs::exists(dir / "pipe.truth.json"));
  ExpectRefused(Mpcal(dir, {"simulate-log", study, "--out", "/dev/null"}),
                {"'/dev/null' is not a regular file"});
}

// design.yaml names positions.csv relative to its own folder: crlb and run work from
// inside the folder, from outside it, and after it moved.
TEST(OutputSafety, ACalibrationFolderWorksFromAnywhereAndAfterAMove) {
  const TempDir dir = FreshTempDir("safety_design");
  LogAndCalibration(dir);
  EXPECT_EQ(Mpcal(dir / "cal", {"crlb", "design.yaml"}).status, 0);
  EXPECT_EQ(Mpcal(dir, {"crlb", "cal/design.yaml"}).status, 0);
  fs::create_directories(dir / "moved");
  fs::rename(dir / "cal", dir / "moved" / "cal");
  const Outcome moved = Mpcal(dir / "moved", {"crlb", "cal/design.yaml"});
  EXPECT_EQ(moved.status, 0) << moved.error;
  EXPECT_EQ(Mpcal(dir / "moved" / "cal", {"crlb", "./design.yaml"}).status, 0);
}

// calibrate --trials 0 after a run with a prediction: the earlier prediction/ is
// removed and a note says so.
TEST(OutputSafety, CalibrateWithoutTrialsRemovesAnEarlierPrediction) {
  const TempDir dir = FreshTempDir("safety_prediction");
  LogAndCalibration(dir);
  const std::vector<std::string> calibrate = {
      "calibrate", "imu.csv",         "--sensor", "accelerometer", "--units",
      "counts",    "--nominal-scale", "300",      "--out",         "cal"};
  std::vector<std::string> with = calibrate;
  with.insert(with.end(), {"--trials", "20"});
  ASSERT_EQ(Mpcal(dir, with).status, 0);
  ASSERT_TRUE(fs::exists(dir / "cal" / "prediction" / "summary.csv"));
  std::vector<std::string> without = calibrate;
  without.insert(without.end(), {"--trials", "0"});
  const Outcome o = Mpcal(dir, without);
  EXPECT_EQ(o.status, 0) << o.error;
  EXPECT_NE(o.error.find("removed the earlier prediction"), std::string::npos) << o.error;
  EXPECT_FALSE(fs::exists(dir / "cal" / "prediction"));
}

// A second process on a folder in use is refused at once naming the first (a
// --resume, a fresh run); when the first has ended, its folder is free again.
TEST(OutputSafety, AFolderInUseIsRefusedNamingTheProcess) {
  const TempDir dir = FreshTempDir("safety_lock");
  fs::create_directories(dir);
  const pid_t first = StartMpcalBinary(
      {"run", kConfigs + "table1.yaml", "--out", "busy", "--trials", "100000", "--set",
       "noise_generation=raw", "--no-progress", "--threads", "1"},
      dir.path());
  ASSERT_GT(first, 0);
  // The lock file holds the first's pid once it has the folder (it starts at once).
  const std::string pid = std::to_string(first);
  int status = 0;
  while (ReadFile(dir / "busy" / ".mpcal.lock") != pid) {
    ASSERT_EQ(waitpid(first, &status, WNOHANG), 0) << "the first run ended early";
    ::usleep(10000);
  }
  for (const char* extra : {"--resume", "--no-progress"}) {
    ExpectRefused(Mpcal(dir, {"run", kConfigs + "table1.yaml", "--out", "busy",
                              "--trials", "10", extra}),
                  {"in use by another mpcal process (pid " + pid + ")"});
  }
  ExpectRefused(Mpcal(dir, {"crlb", kConfigs + "table1.yaml", "--out", "./busy"}),
                {"(pid " + pid + ")"});
  ::kill(first, SIGTERM);
  waitpid(first, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << status;
  EXPECT_FALSE(fs::exists(dir / "busy" / ".mpcal.lock"));
}

// calibrate stopped by SIGINT once its files are written (before or during the
// prediction): exit 130 and one line of what it kept; run again, it completes (the
// unfinished prediction is its own earlier output).
TEST(OutputSafety, AnInterruptedCalibrateSaysWhatItKept) {
  const TempDir dir = FreshTempDir("safety_interrupt");
  LogAndCalibration(dir);
  fs::remove_all(dir / "cal");
  const fs::path err = dir / "stderr";
  const pid_t pid =
      StartMpcalBinary({"calibrate", "imu.csv", "--sensor", "accelerometer", "--units",
                        "counts", "--nominal-scale", "300", "--out", "cal", "--trials",
                        "10000000", "--threads", "1"},
                       dir.path(), err);
  ASSERT_GT(pid, 0);
  int status = 0;
  while (!fs::exists(dir / "cal" / "design.yaml")) {
    ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << ReadFile(err);
    ::usleep(10000);
  }
  ::kill(pid, SIGINT);
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 130) << status;
  const std::string said = ReadFile(err);
  EXPECT_EQ(Lines(said).size(), 1u) << said;
  EXPECT_EQ(said.rfind("mpcal: interrupted: kept calibration.json, "
                       "calibration.imucal.json, report.md,",
                       0),
            0u)
      << said;
  EXPECT_NE(said.find("in 'cal'"), std::string::npos) << said;
  const Outcome again =
      Mpcal(dir, {"calibrate", "imu.csv", "--sensor", "accelerometer", "--units",
                  "counts", "--nominal-scale", "300", "--out", "cal", "--trials", "20"});
  EXPECT_EQ(again.status, 0) << again.error;
  EXPECT_FALSE(fs::exists(dir / "cal" / "prediction" / "checkpoint.json"));
}

}  // namespace
}  // namespace mpcal::experiments::testing
