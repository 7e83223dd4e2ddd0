// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_shard.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <sstream>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/block_engine.h"
#include "experiments/studies/run_study.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The shard's file as it grows: the header, the blocks so far, rewritten whole.
// A rewrite waits for the checkpoint interval and for ten times the last rewrite's
// duration, so that rewriting a large shard never takes more than ~10 % of the run.
class ShardWriter {
 public:
  ShardWriter(ShardHeader header, fs::path path, Clock::time_point begin)
      : header_(std::move(header)), path_(std::move(path)), begin_(begin) {}

  void Add(const BlockResult& result, int sensors) {
    AppendShardBlock(result, sensors, encoded_);
    ++blocks_;
  }
  std::int64_t blocks() const { return blocks_; }
  void Write() {
    const auto start = Clock::now();
    ShardHeader h = header_;
    h.invocations = header_.invocations + 1;
    h.wall_seconds = header_.wall_seconds + SecondsSince(begin_);
    WriteFileAtomically(path_, ShardBytes(h, blocks_, encoded_));
    last_ = Clock::now();
    last_duration_s_ = SecondsSince(start);
  }
  void WriteEvery(double interval_s) {
    if (SecondsSince(last_) >= std::max(interval_s, 10 * last_duration_s_)) Write();
  }

 private:
  ShardHeader header_;  // as the run started: the invocations and time before it
  fs::path path_;
  Clock::time_point begin_;
  std::string encoded_;
  std::int64_t blocks_ = 0;
  Clock::time_point last_ = Clock::now();
  double last_duration_s_ = 0.0;
};

// The shard file a run starts from: the one it resumes (checked against `header`),
// or none (refusing to overwrite an unfinished shard).
std::optional<Shard> ShardToResume(const ShardHeader& header, const fs::path& dir,
                                   bool resume) {
  const fs::path path = dir / kShardFileName;
  if (!resume) {
    if (fs::exists(path) && !ReadShard(dir).complete()) {
      throw ConfigError("'" + dir.string() + "' holds an unfinished shard (" +
                        std::string(kShardFileName) +
                        "): continue it with --resume, or remove it to start afresh");
    }
    return std::nullopt;
  }
  if (!fs::exists(path)) {
    throw ConfigError("--resume: no " + std::string(kShardFileName) + " in '" +
                      dir.string() + "'");
  }
  Shard found = ReadShard(dir);
  const auto refuse = [&](const std::string& why) {
    throw ConfigError("--resume: the shard in '" + dir.string() +
                      "' does not belong to this run: " + why);
  };
  if (const auto why =
          FingerprintMismatch(header.fingerprint, found.header.fingerprint)) {
    refuse(*why);
  }
  if (!(found.header.shard == header.shard)) {
    refuse("it is shard " + std::to_string(found.header.shard.index) + "/" +
           std::to_string(found.header.shard.count));
  }
  if (found.header.study_blocks != header.study_blocks) refuse("its schedule differs");
  return found;
}

std::int64_t TrialsOfShard(const StudyBlocks& blocks, const ShardSpec& shard) {
  std::int64_t trials = 0;
  for (std::int64_t k = 0; k < shard.BlocksOf(blocks.schedule.num_blocks()); ++k) {
    const BlockSchedule::Block b = blocks.schedule.at(shard.StudyBlock(k));
    trials += b.end - b.begin;
  }
  return trials;
}

// The blocks of a study read back from its shards, delivered in the order claimed
// (the block order: no local thread claims any).
class ShardBlocks final : public RemoteWorkers<BlockResult> {
 public:
  explicit ShardBlocks(std::vector<ShardReader>& by_index) : shards_(by_index) {}
  int threads() const override { return 1; }
  void Serve(BlockPort<BlockResult>& port) override {
    const auto count = static_cast<std::int64_t>(shards_.size());
    for (;;) {
      const std::int64_t b = port.Claim();
      if (b == BlockPort<BlockResult>::kNoMore) return;
      if (b == BlockPort<BlockResult>::kNoRoom) {
        port.Wait(std::chrono::milliseconds(1));
        continue;
      }
      // A shard's k-th block is study block (I - 1) + k N, claimed in this order.
      port.Deliver(b, shards_[static_cast<std::size_t>(b % count)].Next());
    }
  }

 private:
  std::vector<ShardReader>& shards_;
};

// Every shard of one study, each complete, in shard order; ConfigError otherwise.
std::vector<ShardReader> ShardsByIndex(std::span<const fs::path> dirs) {
  if (dirs.empty()) throw ConfigError("merge: no shard folders given");
  std::map<std::int64_t, fs::path> given;
  std::vector<ShardReader> shards;
  for (const fs::path& dir : dirs) {
    const Activity activity("reading the shard in '" + dir.string() + "'");
    ShardReader s = OpenShard(dir);
    const ShardHeader& h = s.header();
    const std::string name = "shard " + std::to_string(h.shard.index) + "/" +
                             std::to_string(h.shard.count) + " ('" + dir.string() + "')";
    if (!s.complete()) {
      throw ConfigError("merge: " + name + " is unfinished (" +
                        std::to_string(s.blocks()) + " of " +
                        std::to_string(h.shard.BlocksOf(h.study_blocks)) +
                        " blocks): continue it with the same command and --resume");
    }
    if (!shards.empty()) {
      const ShardHeader& first = shards.front().header();
      const std::string against = " as '" + dirs.front().string() + "'";
      if (const auto why = FingerprintMismatch(first.fingerprint, h.fingerprint)) {
        throw ConfigError("merge: " + name + " is not of the same study" + against +
                          ": " + *why);
      }
      if (h.shard.count != first.shard.count) {
        throw ConfigError("merge: " + name + " is one of " +
                          std::to_string(h.shard.count) + " shards, not of " +
                          std::to_string(first.shard.count) + against);
      }
      if (h.config_path != first.config_path || h.overrides != first.overrides ||
          h.study_command != first.study_command ||
          h.study_blocks != first.study_blocks) {
        throw ConfigError("merge: " + name + " was run by another command" + against);
      }
    }
    if (const auto [at, inserted] = given.emplace(h.shard.index, dir); !inserted) {
      throw ConfigError("merge: shard " + std::to_string(h.shard.index) +
                        " is given twice: '" + at->second.string() + "' and '" +
                        dir.string() + "'");
    }
    shards.push_back(std::move(s));
  }
  const std::int64_t count = shards.front().header().shard.count;
  std::ostringstream missing;
  for (std::int64_t i = 1; i <= count; ++i) {
    if (!given.contains(i)) missing << (missing.tellp() > 0 ? ", " : "") << i;
  }
  if (missing.tellp() > 0) {
    throw ConfigError("merge: of " + std::to_string(count) +
                      " shards, these are missing: " + missing.str());
  }
  std::sort(shards.begin(), shards.end(), [](const ShardReader& a, const ShardReader& b) {
    return a.header().shard.index < b.header().shard.index;
  });
  return shards;
}

}  // namespace

ShardRunOutcome RunStudyShard(const StudyConfig& study, const ShardSpec& shard,
                              const ShardOrigin& origin, const RunStudyOptions& options) {
  const auto begin = Clock::now();
  const std::vector<StudyPoint> points = StudyPoints(study);
  const StudyBlocks blocks = MakeStudyBlocks(points, options.block_size);
  CheckStudyDesign(study, points);
  const std::int64_t block_size = blocks.schedule.block_size();
  ShardHeader header{StudyFingerprint(study, block_size),
                     origin.config_path,
                     origin.overrides,
                     options.study_command,
                     shard,
                     blocks.schedule.num_blocks(),
                     0,
                     0.0};
  OutputFolder folder(options.out_dir, StudyInputFiles(study, origin.config_path));
  // A shard file is mpcal's by its format (ReadShard checks it).
  folder.Claim(std::vector<std::string>{kShardFileName},
               OutputFolder::Check::kInputsOnly);
  std::optional<Shard> resumed = ShardToResume(header, options.out_dir, options.resume);
  if (resumed) {
    header.invocations = resumed->header.invocations;
    header.wall_seconds = resumed->header.wall_seconds;
  }
  ShardWriter writer(header, options.out_dir / kShardFileName, begin);
  ShardRunOutcome o;
  o.blocks = shard.BlocksOf(blocks.schedule.num_blocks());
  o.trials = TrialsOfShard(blocks, shard);
  const auto sensors_of = [&](std::int64_t k) {
    const BlockSchedule::Block b = blocks.schedule.at(shard.StudyBlock(k));
    return static_cast<int>(blocks.plan[b.point].sensors.size());
  };
  if (resumed) {
    for (const BlockResult& r : resumed->blocks) {
      writer.Add(r, sensors_of(writer.blocks()));
      o.trials_done += r.accumulator.trials;
    }
  }
  const Activity activity("computing shard " + std::to_string(shard.index) + "/" +
                          std::to_string(shard.count) + " (" + std::to_string(o.trials) +
                          " trials)");
  o.blocks_done = RunBlocksInOrder(
      o.blocks, writer.blocks(), options.threads, options.stop,
      [&](std::int64_t k, int /*thread*/) {
        const BlockSchedule::Block b = blocks.schedule.at(shard.StudyBlock(k));
        return RunBlock(blocks.plan[b.point], b.begin, b.end, options.stop);
      },
      [&](std::int64_t k, BlockResult&& result) {
        writer.Add(result, sensors_of(k));
        o.trials_done += result.accumulator.trials;
        if (options.on_progress) options.on_progress(o.trials_done, o.trials);
        writer.WriteEvery(options.checkpoint_interval_s);
      });
  writer.Write();
  o.complete = o.blocks_done == o.blocks;
  o.interrupted = options.stop != nullptr && options.stop->load();
  o.wall_seconds = SecondsSince(begin);
  folder.Commit();
  return o;
}

MergedStudy MergeStudyShards(std::span<const fs::path> dirs,
                             const RunStudyOptions& options) {
  std::vector<ShardReader> shards = ShardsByIndex(dirs);
  const ShardHeader h = shards.front().header();
  // The study the shards ran, as their header records it (the study file, resolved).
  MergedStudy merged{ParseStudyConfig(h.fingerprint.study_yaml,
                                      "the study of " + shards.front().source()),
                     {}};
  const RunFingerprint expected =
      StudyFingerprint(merged.config, h.fingerprint.block_size);
  if (const auto why = FingerprintMismatch(expected, h.fingerprint)) {
    throw ConfigError("merge: the shards do not belong to the study '" + h.config_path +
                      "' as this binary loads it: " + *why);
  }
  const std::vector<StudyPoint> points = StudyPoints(merged.config);
  if (MakeStudyBlocks(points, h.fingerprint.block_size).schedule.num_blocks() !=
      h.study_blocks) {
    throw ConfigError("merge: the shards' schedule is not the study's");
  }
  ShardBlocks blocks(shards);
  RunStudyOptions run_options = options;
  run_options.threads = 0;
  run_options.remote = &blocks;
  run_options.block_size = h.fingerprint.block_size;
  run_options.study_command = h.study_command;
  run_options.study_source = h.config_path;
  run_options.resume = false;
  run_options.stop = nullptr;
  for (const fs::path& dir : dirs) run_options.inputs.push_back(dir / kShardFileName);
  merged.run = RunStudy(merged.config, run_options);
  return merged;
}

}  // namespace mpcal::experiments
