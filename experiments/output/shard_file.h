// SPDX-License-Identifier: BSD-3-Clause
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
// Integers little-endian. The checksum refuses a truncated or altered file. Each
// block carries its own format version (block_codec.h), so a shard of release 0.1,
// its blocks in that release's encoding, or of block format 3, reads as it did.

#include <cstdint>
#include <filesystem>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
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

// A shard read block by block (what the merge holds of each shard: its header and
// a file position). Opening checks the format and checksum (one pass over the file),
// the header's fields, that it holds no more blocks than its shard has and that
// their lengths fill the file; each block is checked as it is read
// (DecodeBlockResult). Throws ConfigError naming `source` and what is wrong.
class ShardReader {
 public:
  ShardReader(std::unique_ptr<std::istream> in, std::string source);
  const ShardHeader& header() const { return header_; }
  const std::string& source() const { return source_; }
  std::int64_t blocks() const { return blocks_; }  // that the file holds
  bool complete() const {
    return blocks_ == header_.shard.BlocksOf(header_.study_blocks);
  }
  BlockResult Next();  // the next block (ConfigError past the last)

 private:
  [[noreturn]] void Fail(const std::string& what) const;
  std::string Read(std::uint64_t n, const char* what);
  std::uint64_t ReadLength(const char* what);
  void CheckChecksum();
  void CheckBlockLengths();

  std::unique_ptr<std::istream> in_;
  std::string source_;
  std::streamoff body_end_ = 0;  // where the trailer begins
  ShardHeader header_;
  std::int64_t blocks_ = 0;
  std::int64_t read_ = 0;
};

// The shard in `bytes`, read whole (ShardReader's checks, and every block's).
Shard ParseShard(const std::string& bytes, const std::string& source);
// dir/shard.mpcal, opened or read whole; ConfigError naming the file when missing
// or invalid.
ShardReader OpenShard(const std::filesystem::path& dir);
Shard ReadShard(const std::filesystem::path& dir);

}  // namespace mpcal::experiments
