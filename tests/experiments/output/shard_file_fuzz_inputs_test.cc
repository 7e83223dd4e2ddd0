// SPDX-License-Identifier: BSD-3-Clause
// Replays shard_file_fuzz's inputs in the normal suite (fuzz_inputs.h): the seed
// corpus (tests/fuzz/corpus/shard_file/) and every input the fuzzer ever failed on
// (tests/fuzz/regressions/shard_file/), through the target's own code
// (tests/fuzz/shard_file_checks.h): each input as it is and with its trailer's
// checksum repaired must give a valid shard or a ConfigError.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/engine/block_codec.h"
#include "experiments/output/shard_file.h"
#include "tests/experiments/fuzz_inputs.h"
#include "tests/experiments/test_files.h"
#include "tests/fuzz/shard_file_checks.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;

// "" for a valid shard or a ConfigError; else what went wrong.
std::string ShardProblemOf(const std::string& bytes) {
  return testing::ProblemOf(
      [&] { return fuzzing::ShardProblem(ParseShard(bytes, "<fuzz>")); });
}

// The word a shard's first block begins with: the format version, or a sensor word
// of release 0.1 (engine/block_codec.h); 0 without blocks.
std::uint32_t FirstBlockWord(const std::string& bytes) {
  constexpr std::size_t kMagic = 12;  // "mpcal shard\n"
  std::uint64_t header = 0;
  std::memcpy(&header, bytes.data() + kMagic, sizeof header);
  const std::size_t block = kMagic + 8 + header + 8;  // after the block's length
  if (block + 4 > bytes.size()) return 0;
  std::uint32_t word = 0;
  std::memcpy(&word, bytes.data() + block, sizeof word);
  return word;
}

// The seeds are shards `mpcal run --shard` wrote, each accepted as it is, its
// trailer already the one the repair writes; together they hold a shard of more than
// one block, blocks with records, blocks of one sensor and of two (the two ways
// the round trip of ShardProblem encodes a block), blocks from before the sketches
// existed, a population's with sketches and navigation cells, the frame rotation of
// the gyroscope by integration, histograms, and blocks of every encoding: release
// 0.1's (a sensor word first), format 3's (format_3_*) and this version's
// (format_4_*, the same studies and a histogram's: format_4_binned).
TEST(ShardFileFuzzInputs, TheSeedsAreShardsOfOneAndTwoSensorsWithRecords) {
  const std::vector<fs::path> files = testing::FuzzInputs("shard_file", {"corpus"});
  ASSERT_EQ(files.size(), 11u);
  bool several_blocks = false, records = false, one_sensor = false, two_sensors = false;
  bool navigation = false, sketches = false, no_sketches = false, rotation = false;
  bool histograms = false;
  int format_4 = 0, format_3 = 0, release_0_1 = 0;
  for (const fs::path& file : files) {
    const std::string bytes = testing::ReadFile(file);
    EXPECT_EQ(fuzzing::WithShardChecksum(bytes), bytes) << file;
    const Shard shard = ParseShard(bytes, file.string());
    EXPECT_TRUE(shard.complete()) << file;
    const std::uint32_t word = FirstBlockWord(bytes);
    ++(word == kBlockFormatVersion ? format_4 : word == 3 ? format_3 : release_0_1);
    several_blocks |= shard.blocks.size() > 1;
    for (const BlockResult& block : shard.blocks) {
      records |= !block.records.empty();
      navigation |= !block.accumulator.navigation.empty();
      rotation |= block.accumulator.sensors[1].has_frame_rotation();
      (block.accumulator.sensors[0].abs_error[0].empty() ? no_sketches : sketches) = true;
      histograms |= !block.accumulator.sensors[0].abs_error[0].exact();
      (fuzzing::SensorsToEncode(block) == 1 ? one_sensor : two_sensors) = true;
    }
  }
  EXPECT_TRUE(several_blocks);
  EXPECT_TRUE(records);
  EXPECT_TRUE(one_sensor);
  EXPECT_TRUE(two_sensors);
  EXPECT_TRUE(navigation && sketches && no_sketches && rotation && histograms);
  EXPECT_EQ(format_4, 4);
  EXPECT_EQ(format_3, 3);
  EXPECT_EQ(release_0_1, 4);
}

// The seeds of format 3 and 4 were written by the same commands (tests/fuzz/README.md),
// a version apart: their blocks read back as the same state and records, bit for bit.
TEST(ShardFileFuzzInputs, TheSeedsOfFormats3And4HoldTheSameBlocks) {
  const fs::path corpus = fs::path(MPCAL_SOURCE_DIR) / "tests/fuzz/corpus/shard_file";
  for (const char* study :
       {"two_sensors_with_trials", "integration", "population_with_navigation"}) {
    SCOPED_TRACE(study);
    const std::string old = std::string("format_3_") + study + ".mpcal";
    const std::string now = std::string("format_4_") + study + ".mpcal";
    const Shard format_3 = ParseShard(testing::ReadFile(corpus / old), old);
    const Shard format_4 = ParseShard(testing::ReadFile(corpus / now), now);
    ASSERT_EQ(format_3.blocks.size(), format_4.blocks.size());
    for (std::size_t k = 0; k < format_3.blocks.size(); ++k) {
      EXPECT_TRUE(fuzzing::SameBlock(format_3.blocks[k], format_4.blocks[k])) << k;
    }
  }
}

// An edit of the header is refused by the checksum as it is; the repaired trailer
// takes it on to the header's checks, which here accept it.
TEST(ShardFileFuzzInputs, TheRepairedChecksumTakesAnEditPastTheTrailer) {
  const std::string seed =
      testing::ReadFile(fs::path(MPCAL_SOURCE_DIR) / "tests/fuzz/corpus/shard_file" /
                        "two_sensors_one_block.mpcal");
  std::string edited = seed;
  const std::size_t at = edited.find("\"invocations\":1");
  ASSERT_NE(at, std::string::npos);
  edited[at + std::string("\"invocations\":").size()] = '2';
  EXPECT_THROW(ParseShard(edited, "<edited>"), ConfigError);
  const Shard repaired = ParseShard(fuzzing::WithShardChecksum(edited), "<repaired>");
  EXPECT_EQ(repaired.header.invocations, 2);
  EXPECT_EQ(fuzzing::ShardProblem(repaired), "");
}

TEST(ShardFileFuzzInputs, EveryInputGivesAValidShardOrAConfigError) {
  testing::ForEachFuzzInput("shard_file", [](const std::string& bytes) {
    EXPECT_EQ(ShardProblemOf(bytes), "");
    EXPECT_EQ(ShardProblemOf(fuzzing::WithShardChecksum(bytes)), "")
        << "with its trailer's checksum repaired";
  });
}

}  // namespace
}  // namespace mpcal::experiments
