// SPDX-License-Identifier: BSD-3-Clause
// Running, interrupting and resuming a study of every kind, in process and without
// timing: a stop is requested from the progress callback after a given number of
// trials, and a kill -9 is emulated by copying the output folder at that moment (the
// files on disk are all a killed process leaves). Every resumed run must give the
// bytes of an uninterrupted one. After a stop, the blocks in flight still finish:
// with 2 threads at most 4 * 2 + 4 + 2 * 2 = 16 blocks of 64 trials, 1024 trials
// (block_engine.h); every stop below leaves more than that to do.
#include "experiments/studies/point_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/checkpoint_file.h"
#include "experiments/studies/run_study.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = R"(
name: resumable
seed: 11
noise_generation: aggregate
sample_rate_hz: 819.2
write_trials: true
)";

// One study of every kind, small: 64-trial blocks make a dozen or more blocks each.
std::vector<std::string> StudiesOfEveryKind() { return EveryStudyKind(kHeader, 1500); }

RunStudyOptions Options(const fs::path& dir) {
  RunStudyOptions o;
  o.out_dir = dir;
  o.threads = 2;
  o.block_size = 64;
  o.command_line = "test";
  o.checkpoint_interval_s = 0.0;  // a checkpoint after every block
  return o;
}

// BlockSizeFor: trials of 2^24 samples' work per block, 1 to 256 (point_runner.h).
TEST(BlockSizeFor, LongTrialsGetSmallBlocks) {
  const auto study = [](const std::string& design, const std::string& noise,
                        bool both_sensors) {
    return ParseStudyConfig(
        Concat({"study: monte_carlo\nname: b\nseed: 1\nsample_rate_hz: 819.2\n", design,
                "\nnoise_generation: ", noise, "\n", kAccelerometerYaml,
                both_sensors ? kGyroscopeYaml : ""}),
        "t.yaml");
  };
  const auto block = [](std::vector<StudyConfig> configs) {
    std::vector<StudyPoint> points;
    for (StudyConfig& c : configs)
      points.push_back({.cells = {}, .config = std::move(c)});
    return BlockSizeFor(points);
  };
  const std::string table1 = "positions: cube26\nsamples_per_position: 4100\ntrials: 9";
  // Aggregate: 2 sensors x 26 positions x 64 = 3328 samples' work; 5041 would fit.
  const StudyConfig aggregate = study(table1, "aggregate", true);
  EXPECT_EQ(block({aggregate}), 256);
  // Raw: 2 x 26 x 4100 = 213200 samples; 2^24 / 213200 = 78.7.
  const StudyConfig raw = study(table1, "raw", true);
  EXPECT_EQ(block({raw}), 78);
  // The costliest point of a multi-point study decides.
  EXPECT_EQ(block({aggregate, raw}), 78);
  // A trial longer than a block's work: one trial a block.
  EXPECT_EQ(block({study("positions: cube26\nsamples_per_position: 100000000\ntrials: 2",
                         "raw", false)}),
            1);
  EXPECT_EQ(block({study("positions: fibonacci:1000000\nsamples_per_position: 1\n"
                         "trials: 2",
                         "aggregate", false)}),
            1);
}

// A gyroscope from a whole log: 320 samples' work per rest sample by integration, 80
// by known-angle turns, beside the accelerometer's one (point_runner.h). So a
// prediction of 200 trials is many blocks, not one block of 256 on one thread.
TEST(BlockSizeFor, AGyroscopeFromALogGetsBlocksOfItsFitsCost) {
  const auto block = [](std::vector<std::string> overrides) {
    std::vector<StudyPoint> points;
    points.push_back(
        {.cells = {},
         .config = LoadStudyConfig(
             std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/turntable_or_not.yaml",
             overrides)});
    return BlockSizeFor(points);
  };
  // 36 poses x 300 = 10800 samples: 2^24 / (10800 x 321) = 4.84.
  EXPECT_EQ(block({}), 4);
  // Six faces x 1733 = 10398 samples: 2^24 / (10398 x 81) = 19.9.
  EXPECT_EQ(block({"gyroscope.method=known_angle", "accelerometer.method=mspm",
                   "positions=six", "samples_per_position=1733",
                   "log.known_angle_turn_deg=360", "log.known_angle_turn_s=4"}),
            19);
  // The same poses with the gyroscope on a turntable: raw samples, 2 x 10800.
  EXPECT_EQ(block({"gyroscope.method=mmpm"}), 256);
}

// BatchBlocksFor: blocks of 2^27 samples' work per batch, at least one
// (point_runner.h), from the costliest point and the block size.
TEST(BatchBlocksFor, ShortBlocksGetLongBatches) {
  const auto study = [](const std::string& noise, int samples) {
    return ParseStudyConfig(
        Concat({"study: monte_carlo\nname: b\nseed: 1\nsample_rate_hz: 819.2\n",
                "positions: cube26\nsamples_per_position: ", std::to_string(samples),
                "\ntrials: 9\nnoise_generation: ", noise, "\n", kAccelerometerYaml,
                kGyroscopeYaml}),
        "t.yaml");
  };
  const auto batch = [](std::vector<StudyConfig> configs, std::int64_t block_size) {
    std::vector<StudyPoint> points;
    for (StudyConfig& c : configs)
      points.push_back({.cells = {}, .config = std::move(c)});
    return BatchBlocksFor(points, block_size);
  };
  // Aggregate, 3328 samples' work a trial: 2^27 / (3328 x 256) = 157.5 blocks.
  const StudyConfig aggregate = study("aggregate", 4100);
  EXPECT_EQ(batch({aggregate}, 256), 157);
  EXPECT_EQ(batch({aggregate}, 1), 40329);  // 2^27 / 3328 = 40329.8
  // Raw, 213200 a trial, at its 78-trial blocks: 2^27 / (213200 x 78) = 8.07; the
  // costliest point of several decides.
  const StudyConfig raw = study("raw", 4100);
  EXPECT_EQ(batch({raw}, 78), 8);
  EXPECT_EQ(batch({aggregate, raw}, 78), 8);
  // A block of more than a batch's work: one block a batch.
  EXPECT_EQ(batch({study("raw", 10000000)}, 1), 1);
}

// The files whose bytes a resumed run must reproduce.
std::vector<std::string> Outputs(const fs::path& dir) {
  std::vector<std::string> files;
  for (const char* name : {"summary.csv", "trials.csv", "report.md", "slopes.csv",
                           "criteria.csv", "directions.csv"}) {
    files.push_back(name + std::string(":") + ReadFile(dir / name));
  }
  return files;
}

// Runs `config` into `dir`, requesting a stop once `stop_after` trials are done; on
// that callback, copies the folder to `snapshot` (if given) as a kill would leave it.
StudyRun RunUntil(const StudyConfig& config, const fs::path& dir, std::int64_t stop_after,
                  const fs::path* snapshot = nullptr) {
  std::atomic<bool> stop{false};
  RunStudyOptions o = Options(dir);
  o.stop = &stop;
  o.on_progress = [&](std::int64_t done, std::int64_t) {
    if (done < stop_after || stop.load()) return;
    if (snapshot != nullptr) fs::copy(dir, *snapshot, fs::copy_options::recursive);
    stop.store(true);
  };
  return RunStudy(config, o);
}

StudyConfig MonteCarlo(const std::vector<std::string>& overrides = {}) {
  return ParseStudyConfig(StudiesOfEveryKind()[0], "mc.yaml", overrides);
}

StudyRun Resume(const StudyConfig& config, const fs::path& dir) {
  RunStudyOptions o = Options(dir);
  o.resume = true;
  return RunStudy(config, o);
}

TEST(StudyRun, EveryKindResumesToTheBytesOfAnUninterruptedRun) {
  for (const std::string& text : StudiesOfEveryKind()) {
    const StudyConfig config = ParseStudyConfig(text, "resumable.yaml");
    SCOPED_TRACE(std::string(StudyKindName(config.kind())));
    const TempDir whole = FreshTempDir("run_whole");
    const StudyRun reference = RunStudy(config, Options(whole));
    ASSERT_TRUE(reference.outcome.complete);
    const std::int64_t total = reference.outcome.trials_requested;
    // After the second block (the first has a checkpoint by then), a quarter, a half.
    for (const std::int64_t stop_after : {std::int64_t{128}, total / 4, total / 2}) {
      const TempDir dir = FreshTempDir("run_stopped");
      const TempDir killed = FreshTempDir("run_killed");
      const StudyRun stopped = RunUntil(config, dir, stop_after, &killed.path());
      ASSERT_TRUE(stopped.outcome.interrupted);
      ASSERT_FALSE(stopped.outcome.complete) << "stopped after " << stop_after;
      EXPECT_TRUE(fs::exists(dir / "checkpoint.json"));
      EXPECT_TRUE(fs::exists(dir / "trials.csv.partial"));
      EXPECT_FALSE(fs::exists(dir / "trials.csv"));
      for (const fs::path* resumed : {&dir.path(), &killed.path()}) {
        const StudyRun run = Resume(config, *resumed);
        EXPECT_TRUE(run.outcome.complete);
        EXPECT_EQ(run.outcome.invocations, 2);
        EXPECT_EQ(Outputs(*resumed), Outputs(whole)) << "stopped after " << stop_after;
        EXPECT_FALSE(fs::exists(*resumed / "checkpoint.json"));
      }
    }
  }
}

// An interrupted multi-point study reports its complete points only and says so.
// Stopped 100 trials into the second of four points of 1500 trials, the first is
// complete, and at most 16 more blocks (1024 trials) finish: not the second.
TEST(StudyRun, AnInterruptedSweepReportsItsCompletePoints) {
  const StudyConfig config = ParseStudyConfig(StudiesOfEveryKind()[3], "sweep.yaml");
  const TempDir dir = FreshTempDir("run_sweep_stopped");
  const StudyRun run = RunUntil(config, dir, 1600);
  ASSERT_FALSE(run.outcome.complete);
  const std::vector<const PointResult*> complete = CompletePoints(run);
  ASSERT_EQ(complete.size(), 1u);
  const std::string report = ReadFile(dir / "report.md");
  EXPECT_NE(report.find("**Interrupted**: 1 of 4 points complete (`0, mspm`)"),
            std::string::npos)
      << report;
  EXPECT_EQ(report.find("| 0 | mpm |"), std::string::npos) << report;
  const std::vector<std::string> summary = Lines(ReadFile(dir / "summary.csv"));
  EXPECT_EQ(summary.size(), 1u + 9u);  // the header, the point's nine rows
}

// A stop requested while the last blocks are in flight: they finish, the outputs are
// complete (no checkpoint is left), and the run still reports the interruption (the
// CLI exits 130, never 0, after a signal).
TEST(StudyRun, AStopDuringTheLastBlocksIsStillAnInterruption) {
  const StudyConfig config = MonteCarlo();
  const TempDir dir = FreshTempDir("run_last");
  const StudyRun run = RunUntil(config, dir, config.trials);
  EXPECT_TRUE(run.outcome.interrupted);
  EXPECT_TRUE(run.outcome.complete);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
  EXPECT_TRUE(fs::exists(dir / "trials.csv"));
}

std::string ResumeError(const StudyConfig& config, const fs::path& dir) {
  try {
    Resume(config, dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the resume was accepted";
  return "";
}

TEST(StudyRun, AResumeUnderAnotherStudyOrBinaryIsRefusedNamingWhy) {
  const TempDir dir = FreshTempDir("run_refused");
  RunUntil(MonteCarlo(), dir, 128);
  const std::string other = ResumeError(MonteCarlo({"seed=12"}), dir);
  EXPECT_NE(other.find("different study file or --set values"), std::string::npos)
      << other;
  // The same checkpoint, as another build would have written it (a valid checksum).
  const fs::path path = dir / "checkpoint.json";
  Checkpoint c = ReadCheckpoint(path);
  c.fingerprint.revision = "0000000";
  WriteCheckpoint(path, c);
  const std::string rebuilt = ResumeError(MonteCarlo(), dir);
  EXPECT_NE(rebuilt.find("rebuilt binary"), std::string::npos) << rebuilt;
}

// A positions CSV that changes between the run and the resume is named.
TEST(StudyRun, AResumeAfterAnInputFileChangedIsRefusedNamingIt) {
  const TempDir dir = FreshTempDir("run_input");
  fs::create_directories(dir);
  const fs::path csv = dir / "sets.csv";
  const auto write_set = [&](double z) {
    std::ofstream out(csv);
    out << "x,y,z\n";
    for (const auto& u : sim::MakePositionSet("cube26").directions) {
      out << u.x() << ',' << u.y() << ',' << (u.z() == 0 ? z : u.z()) << '\n';
    }
  };
  write_set(0.0);
  const StudyConfig before = MonteCarlo({"positions=" + csv.string()});
  ASSERT_EQ(StudyInputs(before).size(), 1u);
  EXPECT_EQ(StudyInputs(before)[0].first, csv.string());
  RunUntil(before, dir / "out", 128);
  write_set(-0.0);  // the same directions, other bytes
  const std::string error =
      ResumeError(MonteCarlo({"positions=" + csv.string()}), dir / "out");
  EXPECT_NE(error.find("the file '" + csv.string() + "' has changed"), std::string::npos)
      << error;
}

// A damaged checkpoint or partial trials file is refused, and nothing is written.
TEST(StudyRun, ADamagedCheckpointOrPartialFileIsRefused) {
  const StudyConfig config = MonteCarlo();
  const TempDir dir = FreshTempDir("run_damaged");
  RunUntil(config, dir, 128);
  const fs::path checkpoint = dir / "checkpoint.json";
  const fs::path partial = dir / "trials.csv.partial";
  const std::string good = ReadFile(checkpoint);
  const std::string good_partial = ReadFile(partial);
  const auto write = [](const fs::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  };
  write(checkpoint, good.substr(0, good.size() / 2));  // truncated
  EXPECT_NE(ResumeError(config, dir).find("not JSON"), std::string::npos);
  // next_block one higher: how many blocks finished before the interrupt depends on
  // the machine's speed, so the edit must differ from whatever value was written.
  std::string edited = good;
  const std::size_t value = edited.find("\"next_block\": ") + 14;
  const std::size_t digits = edited.find_first_not_of("0123456789", value) - value;
  edited.replace(value, digits,
                 std::to_string(std::stoll(edited.substr(value, digits)) + 1));
  write(checkpoint, edited);
  EXPECT_NE(ResumeError(config, dir).find("checksum"), std::string::npos);
  write(checkpoint, good);
  std::string edited_partial = good_partial;
  edited_partial[edited_partial.size() / 2] ^= 1;
  write(partial, edited_partial);
  EXPECT_NE(ResumeError(config, dir).find("differs from what its checkpoint recorded"),
            std::string::npos);
  write(partial, good_partial.substr(0, good_partial.size() / 2));
  EXPECT_NE(ResumeError(config, dir).find("shorter than"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "trials.csv"));
  EXPECT_EQ(ReadFile(checkpoint), good);
}

// A fresh run refuses a folder with an unfinished run and clears an earlier run's
// files otherwise, so that no stale trials.csv sits beside fresh results.
TEST(StudyRun, AFreshRunClearsAnEarlierRunAndRefusesAnUnfinishedOne) {
  const TempDir dir = FreshTempDir("run_fresh");
  RunUntil(MonteCarlo(), dir, 128);
  try {
    RunStudy(MonteCarlo(), Options(dir));
    ADD_FAILURE() << "a fresh run over an unfinished one was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  fs::remove(dir / "checkpoint.json");
  const StudyRun complete = RunStudy(MonteCarlo(), Options(dir));
  EXPECT_NE(std::find(complete.cleared_files.begin(), complete.cleared_files.end(),
                      "trials.csv.partial"),
            complete.cleared_files.end());
  const StudyRun without = RunStudy(MonteCarlo({"write_trials=false"}), Options(dir));
  EXPECT_NE(
      std::find(without.cleared_files.begin(), without.cleared_files.end(), "trials.csv"),
      without.cleared_files.end());
  EXPECT_FALSE(fs::exists(dir / "trials.csv"));
}

// A run without a folder (the Python module's) writes nothing and keeps every file
// a run into a folder writes, with the same bytes: trials.csv too, which a run into
// a folder streams to disk instead of keeping. run.json records times, so it is the
// one file compared by its presence alone; manifest.json is compared before the
// folder adds its record of outputs.
TEST(StudyRun, ARunInMemoryKeepsTheFilesOfARunIntoAFolder) {
  for (const std::string& text : StudiesOfEveryKind()) {
    const StudyConfig config = ParseStudyConfig(text, "resumable.yaml");
    SCOPED_TRACE(std::string(StudyKindName(config.kind())));
    const TempDir dir = FreshTempDir("run_in_folder");
    const StudyRun on_disk = RunStudy(config, Options(dir));
    const TempDir cwd = FreshTempDir("run_in_memory");
    fs::create_directories(cwd.path());
    const fs::path before = fs::current_path();
    fs::current_path(cwd);
    const StudyRun in_memory = RunStudy(config, Options(""));
    fs::current_path(before);
    EXPECT_TRUE(fs::is_empty(cwd));
    ASSERT_TRUE(in_memory.outcome.complete);
    EXPECT_EQ(in_memory.files.at("trials.csv"), ReadFile(dir / "trials.csv"));
    EXPECT_FALSE(on_disk.files.contains("trials.csv"));
    for (const auto& [name, content] : on_disk.files) {
      if (name == "run.json") continue;
      ASSERT_TRUE(in_memory.files.contains(name)) << name;
      EXPECT_EQ(in_memory.files.at(name), content) << name;
      // what the folder holds (its manifest gains the record of its outputs)
      if (name != "manifest.json") {
        EXPECT_EQ(content, ReadFile(dir / name)) << name;
      }
    }
    EXPECT_GE(on_disk.files.size(), 4u);  // summary, report, manifest, run
    EXPECT_TRUE(in_memory.files.contains("run.json"));
  }
}

// A run in memory has no checkpoint to resume.
TEST(StudyRun, ARunInMemoryCannotResume) {
  RunStudyOptions o = Options("");
  o.resume = true;
  EXPECT_THROW(RunStudy(MonteCarlo(), o), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments::testing
