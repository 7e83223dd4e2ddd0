// SPDX-License-Identifier: BSD-3-Clause
// A study cut into shards (--shard I/N) and merged back writes the bytes of one
// process, for every study kind, any shard count and any order of the shards given;
// an interrupted shard resumes to the same shard; the merge refuses shards that are
// missing, given twice, unfinished, or of another study, naming which.
#include "experiments/studies/study_shard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const std::string kHeader = R"(
name: sharded
seed: 5
noise_generation: aggregate
sample_rate_hz: 819.2
write_trials: true
)";

// One study of every kind, and the population with its yield and navigation cells
// (adis16354_population.yaml at 300 trials, outages of 1 and 10 s: the strapdown's
// steps grow with the longest); 32-trial blocks make 10 or more
// blocks each.
std::vector<std::string> StudiesOfEveryKind() {
  std::vector<std::string> studies = EveryStudyKind(kHeader, 300);
  std::string population = ReadFile(std::string(MPCAL_SOURCE_DIR) +
                                    "/experiments/configs/adis16354_population.yaml");
  const std::string trials = "trials: 2000";
  population.replace(population.find(trials), trials.size(), "trials: 300");
  const std::string durations = "durations_s: [1, 2, 5, 10, 20, 30, 60, 120, 180, 300]";
  population.replace(population.find(durations), durations.size(),
                     "durations_s: [1, 10]");
  studies.push_back(population);
  return studies;
}

RunStudyOptions Options(const fs::path& dir) {
  RunStudyOptions o;
  o.out_dir = dir;
  o.threads = 2;
  o.block_size = 32;
  o.command_line = "test";
  o.study_command = "mpcal run sharded.yaml";
  return o;
}

// Every file a run writes but the manifest (which records the command) and run.json
// (its times).
std::vector<std::string> Outputs(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != "manifest.json" && name != "run.json") {
      files.push_back(name + ":" + ReadFile(entry.path()));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The study file written to `dir`, for the merge to load again.
std::string WriteStudy(const fs::path& dir, const std::string& yaml) {
  fs::create_directories(dir);
  const fs::path path = dir / "sharded.yaml";
  std::ofstream(path) << yaml;
  return path.string();
}

ShardRunOutcome RunShard(const std::string& study_path, ShardSpec shard,
                         const fs::path& dir, const std::atomic<bool>* stop = nullptr,
                         bool resume = false) {
  RunStudyOptions o = Options(dir);
  o.stop = stop;
  o.resume = resume;
  return RunStudyShard(LoadStudyConfig(study_path), shard, {study_path, {}}, o);
}

TEST(StudyShards, EveryKindMergesToTheBytesOfOneProcessInAnyOrder) {
  const TempDir root = FreshTempDir("shards_every_kind");
  for (const std::string& yaml : StudiesOfEveryKind()) {
    const std::string study = WriteStudy(root, yaml);
    const StudyConfig config = LoadStudyConfig(study);
    SCOPED_TRACE(std::string(StudyKindName(config.kind())));
    const fs::path whole = root / "whole";
    fs::remove_all(whole);
    RunStudy(config, Options(whole));
    for (const std::int64_t count : {1, 3, 7}) {
      std::vector<fs::path> dirs;
      for (std::int64_t i = 1; i <= count; ++i) {
        dirs.push_back(root / ("shard_" + std::to_string(i)));
        fs::remove_all(dirs.back());
        EXPECT_TRUE(RunShard(study, {i, count}, dirs.back()).complete);
      }
      std::reverse(dirs.begin(), dirs.end());  // the order given does not matter
      const fs::path merged = root / ("merged_" + std::to_string(count));
      RunStudyOptions o = Options(merged);
      MergeStudyShards(dirs, o);
      EXPECT_EQ(Outputs(merged), Outputs(whole)) << count << " shards";
    }
  }
}

TEST(StudyShards, AnInterruptedShardResumesToTheSameShard) {
  const TempDir root = FreshTempDir("shards_resume");
  const std::string study = WriteStudy(root, StudiesOfEveryKind()[0]);
  RunShard(study, {2, 2}, root / "whole");
  std::atomic<bool> stop{true};  // set before the first block: nothing is computed
  const ShardRunOutcome stopped = RunShard(study, {2, 2}, root / "part", &stop);
  EXPECT_FALSE(stopped.complete);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_THROW(RunShard(study, {2, 2}, root / "part"), ConfigError);  // not afresh
  EXPECT_THROW(RunShard(study, {1, 2}, root / "part", nullptr, true), ConfigError);
  EXPECT_TRUE(RunShard(study, {2, 2}, root / "part", nullptr, true).complete);
  const Shard whole = ReadShard(root / "whole");
  const Shard resumed = ReadShard(root / "part");
  ASSERT_EQ(resumed.blocks.size(), whole.blocks.size());
  EXPECT_EQ(resumed.header.invocations, 2);
  RunShard(study, {1, 2}, root / "first");
  const std::vector<fs::path> dirs = {root / "first", root / "part"};
  MergeStudyShards(dirs, Options(root / "merged"));
  RunStudy(LoadStudyConfig(study), Options(root / "one"));
  EXPECT_EQ(Outputs(root / "merged"), Outputs(root / "one"));
}

// The message of the ConfigError that merging `dirs` throws.
std::string MergeError(const std::vector<fs::path>& dirs, const fs::path& out) {
  try {
    MergeStudyShards(dirs, Options(out));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(merged)";
}

TEST(StudyShards, TheMergeRefusesShardsThatDoNotMakeOneStudy) {
  const TempDir root = FreshTempDir("shards_refused");
  const std::string study = WriteStudy(root, StudiesOfEveryKind()[0]);
  for (std::int64_t i = 1; i <= 3; ++i) {
    RunShard(study, {i, 3}, root / ("s" + std::to_string(i)));
  }
  const fs::path out = root / "out";
  EXPECT_NE(MergeError({root / "s1", root / "s3"}, out).find("missing: 2"),
            std::string::npos);
  EXPECT_NE(MergeError({root / "s1", root / "s2", root / "s3", root / "s2"}, out)
                .find("shard 2 is given twice"),
            std::string::npos);
  // Another study (another seed): its fingerprint differs.
  const fs::path other_dir = root / "other";
  std::string reseeded = StudiesOfEveryKind()[0];
  reseeded.replace(reseeded.find("seed: 5"), 7, "seed: 6");
  const std::string other = WriteStudy(other_dir, reseeded);
  fs::remove(root / "s2" / kShardFileName);
  RunShard(other, {2, 3}, root / "s2");
  EXPECT_NE(MergeError({root / "s1", root / "s2", root / "s3"}, out)
                .find("is not of the same study"),
            std::string::npos);
  // Of another shard count.
  fs::remove_all(root / "s2");
  RunShard(study, {2, 4}, root / "s2");
  EXPECT_NE(MergeError({root / "s1", root / "s2", root / "s3"}, out).find("one of 4"),
            std::string::npos);
  // Unfinished.
  fs::remove_all(root / "s2");
  std::atomic<bool> stop{true};
  RunShard(study, {2, 3}, root / "s2", &stop);
  EXPECT_NE(MergeError({root / "s1", root / "s2", root / "s3"}, out).find("unfinished"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
}

}  // namespace
}  // namespace mpcal::experiments::testing
