#pragma once
// shard.mpcal: what `mpcal run --shard I/N` computed, for `mpcal merge`. Shard I of N
// holds the blocks b = (I - 1) + k N of the study's schedule, k = 0, 1, ..., each as
// its own result (engine/block_codec.h): Chan's merge is not associative in the last
// bit, so the merge must meet every block and merge them in block order to write the
// bytes of one process. A shard run stopped early holds a prefix of its blocks and
// is continued with --resume.
//
//   "mpcal shard\n"
//   u64 n, then n bytes of JSON: the header (ShardHeader)
//   per block: u64 n, then n bytes of its result
//   "sha256 <64 hex digits of every byte before>\n"
//
// Integers little-endian. The checksum refuses a truncated or altered file.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/engine/checkpoint.h"
#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

inline constexpr char kShardFileName[] = "shard.mpcal";

// Shard `index` of `count`, 1-based (a batch array's task ids 1..N).
struct ShardSpec {
  std::int64_t index = 1;
  std::int64_t count = 1;

  // The number of blocks of this shard in a schedule of `study_blocks`.
  std::int64_t BlocksOf(std::int64_t study_blocks) const;
  // The study block of this shard's k-th.
  std::int64_t StudyBlock(std::int64_t k) const { return (index - 1) + k * count; }
  bool operator==(const ShardSpec&) const = default;
};
inline constexpr std::int64_t kMaxShards = std::int64_t{1} << 20;

// "I/N" with 1 <= I <= N <= 2^20; throws ConfigError naming `text`.
ShardSpec ParseShardSpec(const std::string& text);

struct ShardHeader {
  RunFingerprint fingerprint;
  // How the shard's run loaded its study, for the merge to load it again.
  std::string config_path;
  std::vector<std::string> overrides;
  std::string study_command;  // what the reports say made them
  ShardSpec shard;
  std::int64_t study_blocks = 0;  // of the whole schedule
  int invocations = 0;            // runs that contributed
  double wall_seconds = 0.0;      // their time together
};

struct Shard {
  ShardHeader header;
  std::vector<BlockResult> blocks;  // its first blocks, in order

  bool complete() const {
    return static_cast<std::int64_t>(blocks.size()) ==
           header.shard.BlocksOf(header.study_blocks);
  }
};

// The file's bytes; blocks_encoded holds the blocks' encodings one after another,
// each with its u64 length before it (AppendShardBlock).
std::string ShardBytes(const ShardHeader& header, std::int64_t blocks,
                       const std::string& blocks_encoded);
void AppendShardBlock(const BlockResult& result, int sensors,
                      std::string& blocks_encoded);

// The shard in `bytes`, checked: its format, checksum, header fields, that it holds
// no more blocks than its shard has, and every block (DecodeBlockResult). Throws
// ConfigError naming `source` and what is wrong.
Shard ParseShard(const std::string& bytes, const std::string& source);
// dir/shard.mpcal; throws ConfigError naming the file when missing or invalid.
Shard ReadShard(const std::filesystem::path& dir);

}  // namespace mpcal::experiments
