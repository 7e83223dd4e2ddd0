// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A study cut into shards, for a batch-job array without MPI: `mpcal run --shard I/N`
// computes shard I's blocks into DIR/shard.mpcal (output/shard_file.h), and
// `mpcal merge` reads every shard back and writes, through the study's own runner,
// the same files as one process would (trials.csv, summary.csv, report.md, ...).

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/output/shard_file.h"
#include "experiments/studies/point_runner.h"

namespace mpcal::experiments {

// How the shard's study was loaded: the merge loads it again from the same file with
// the same overrides.
struct ShardOrigin {
  std::string config_path;
  std::vector<std::string> overrides;
};

struct ShardRunOutcome {
  std::int64_t blocks_done = 0, blocks = 0;  // of this shard
  std::int64_t trials_done = 0, trials = 0;  // of this shard
  bool complete = false;
  bool interrupted = false;  // a stop was requested: exit 130
  double wall_seconds = 0.0;
};

// Computes shard `shard` of the study into options.out_dir/shard.mpcal, written
// every checkpoint interval and at the end; with options.resume it continues the
// unfinished shard there (refusing one of another study, binary, block size or
// shard). A fresh run refuses a folder with an unfinished shard. Uses out_dir,
// threads, block_size, stop, resume, checkpoint_interval_s, on_progress and
// study_command of `options`.
ShardRunOutcome RunStudyShard(const StudyConfig& study, const ShardSpec& shard,
                              const ShardOrigin& origin, const RunStudyOptions& options);

struct MergedStudy {
  StudyConfig config;
  StudyRun run;
};

// Opens the shards in `dirs` (any order), checks that they are every shard of one
// study, made by this binary, each complete (naming a shard missing, given twice,
// unfinished or of another study), loads the study as the shards' runs did and runs
// it with its blocks read from the shards one at a time, in block order (memory:
// one open file a shard). Uses out_dir, command_line and
// on_progress of `options`. Throws ConfigError.
MergedStudy MergeStudyShards(std::span<const std::filesystem::path> dirs,
                             const RunStudyOptions& options);

}  // namespace mpcal::experiments
