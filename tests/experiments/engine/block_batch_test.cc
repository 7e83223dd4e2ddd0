// SPDX-License-Identifier: BSD-3-Clause
// Batches of blocks (block_batch.h) and their bytes (block_codec.h): merged, in any
// split into batches and from any start, they give the bits of the blocks merged one
// by one; their encoding reads back bit for bit and is refused, with a reason, when
// cut short, padded or inconsistent.
#include "experiments/engine/block_batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/engine/block_codec.h"
#include "experiments/engine/internal/sketch_codec.h"

namespace mpcal::experiments {
namespace {

// A block of `trials` trials as RunBlock makes it: `sensors` sensors (every fifth fit
// of sensor 1 diverged, its frame rotation), `cells` navigation cells (the first of
// every trial), the sketches binned from the start with `binned` (a large point's),
// and the records. The errors have a common offset of 1e3 with a spread of 1e-3, where
// Chan's merge rounds: another grouping of the moments shows in their bits.
BlockResult SomeBlock(std::uint64_t seed, int trials, bool binned, int sensors = 2,
                      std::size_t cells = 2) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);  // test data only
  BlockResult r;
  StudyAccumulator& a = r.accumulator;
  a.navigation.resize(cells);
  if (binned) {
    for (SensorAccumulator& s : a.sensors) {
      for (QuantileSketch& q : s.abs_error) q.StartBinned();
      for (QuantileSketch& q : s.frame_rotation_abs_error) q.StartBinned();
    }
    for (MagnitudeStatistics& c : a.navigation) c.sketch.StartBinned();
  }
  const estimators::ParamVector truth = estimators::ParamVector::Zero();
  for (int trial = 0; trial < trials; ++trial) {
    for (int s = 0; s < sensors; ++s) {
      estimators::Estimate e;
      e.status = s == 1 && trial % 5 == 2 ? estimators::Status::kDiverged
                                          : estimators::Status::kConverged;
      e.iterations = 1 + trial % 9;
      for (int j = 0; j < estimators::kNumParams; ++j) e.xi[j] = 1e3 + 1e-3 * z(rng);
      SensorAccumulator& sensor = a.sensors[static_cast<std::size_t>(s)];
      sensor.Add(e, truth);
      if (s == 1 && e.ok()) {
        sensor.AddFrameRotation(Eigen::Vector3d(z(rng), z(rng), 1e2 + z(rng)) * 1e-3);
      }
      r.records.push_back({trial, s, e.status, e.iterations, e.xi});
    }
    if (cells > 0) a.navigation[0].Add(1e2 + std::abs(z(rng)));
    ++a.trials;
  }
  return r;
}

std::vector<BlockResult> SomeBlocks(bool binned, int sensors = 2, std::size_t cells = 2) {
  std::vector<BlockResult> blocks;
  std::uint64_t seed = 1;
  for (const int trials : {17, 40, 33, 8, 25, 60, 12}) {
    blocks.push_back(SomeBlock(seed++, trials, binned, sensors, cells));
  }
  return blocks;
}

// The batch of blocks [first, end).
BlockResult BatchOf(const std::vector<BlockResult>& blocks, std::size_t first,
                    std::size_t end) {
  BatchBuilder batch;
  for (std::size_t k = first; k < end; ++k) batch.Add(blocks[k]);
  return std::move(batch).Take();
}

// Through the bytes a rank sends.
BlockResult SentAndReceived(const BlockResult& batch, int sensors) {
  std::string bytes;
  AppendBatchResult(batch, sensors, bytes);
  return DecodeBatchResult(bytes);
}

TEST(BlockBatch, MergesToTheBitsOfItsBlocksMergedOneByOne) {
  for (const bool binned : {false, true}) {
    const std::vector<BlockResult> blocks = SomeBlocks(binned);
    // From an empty start, and from a state of earlier blocks (a checkpoint's).
    for (const bool from_a_checkpoint : {false, true}) {
      StudyAccumulator start;
      if (from_a_checkpoint) start = SomeBlock(99, 50, binned).accumulator;
      StudyAccumulator one_by_one = start;
      for (const BlockResult& b : blocks) one_by_one.Merge(b.accumulator);
      const std::vector<std::vector<std::size_t>> splits = {
          {0, 7}, {0, 1, 4, 7}, {0, 3, 5, 6, 7}, {0, 1, 2, 3, 4, 5, 6, 7}};
      for (const std::vector<std::size_t>& cuts : splits) {
        StudyAccumulator merged = start, received = start;
        for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
          const BlockResult batch = BatchOf(blocks, cuts[k], cuts[k + 1]);
          MergeBlockResult(merged, batch);
          MergeBlockResult(received, SentAndReceived(batch, 2));
        }
        EXPECT_TRUE(merged == one_by_one) << binned << from_a_checkpoint << cuts.size();
        EXPECT_TRUE(received == one_by_one) << binned << from_a_checkpoint << cuts.size();
      }
      // The guard: the blocks' moments merged first (one batch of everything), then
      // into the start, are other bits; so the equalities above could fail.
      if (from_a_checkpoint) {
        StudyAccumulator premerged;
        for (const BlockResult& b : blocks) premerged.Merge(b.accumulator);
        StudyAccumulator grouped = start;
        grouped.Merge(premerged);
        EXPECT_FALSE(grouped == one_by_one) << binned;
      }
    }
  }
}

TEST(BlockBatch, OneSensorWithoutCellsMergesAsItsBlocks) {
  const std::vector<BlockResult> blocks = SomeBlocks(true, 1, 0);
  StudyAccumulator one_by_one, received;
  for (const BlockResult& b : blocks) one_by_one.Merge(b.accumulator);
  MergeBlockResult(received, SentAndReceived(BatchOf(blocks, 0, 4), 1));
  MergeBlockResult(received, SentAndReceived(BatchOf(blocks, 4, 7), 1));
  EXPECT_TRUE(received == one_by_one);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(BatchCodec, ReadsBackEveryBit) {
  const std::vector<BlockResult> blocks = SomeBlocks(false);
  const BlockResult batch = BatchOf(blocks, 1, 6);
  const BlockResult back = SentAndReceived(batch, 2);
  EXPECT_EQ(back.blocks, 5);
  EXPECT_TRUE(back.accumulator == batch.accumulator);
  EXPECT_EQ(back.block_moments, batch.block_moments);  // bitwise (RunningMoments ==)
  ASSERT_EQ(back.records.size(), batch.records.size());
  for (std::size_t k = 0; k < back.records.size(); ++k) {
    EXPECT_EQ(back.records[k].trial, batch.records[k].trial);
    EXPECT_EQ(back.records[k].sensor, batch.records[k].sensor);
    for (int j = 0; j < estimators::kNumParams; ++j) {
      EXPECT_TRUE(SameBits(back.records[k].xi[j], batch.records[k].xi[j]));
    }
  }
  // The batch's accumulator holds the moments' counts alone.
  EXPECT_EQ(batch.accumulator.sensors[0].error[0].count, 40 + 33 + 8 + 25 + 60);
  EXPECT_EQ(batch.accumulator.sensors[0].error[0].mean, 0.0);
}

std::string Refusal(std::string_view bytes) {
  try {
    DecodeBatchResult(bytes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(BatchCodec, RefusesDamagedBytesSayingWhy) {
  const std::vector<BlockResult> blocks = SomeBlocks(true);
  BlockResult batch = BatchOf(blocks, 0, 3);  // 90 trials
  batch.records.resize(1);  // the records are a block's (block_codec_test.cc)
  std::string bytes;
  AppendBatchResult(batch, 2, bytes);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    ASSERT_NE(Refusal(std::string_view(bytes).substr(0, cut)).find("invalid"),
              std::string::npos)
        << cut;
  }
  EXPECT_NE(Refusal(bytes + "x").find("length"), std::string::npos);
  // A block's encoding is not a batch's, nor a batch's a block's (as a shard's).
  std::string block;
  AppendBlockResult(blocks[0], 2, block);
  EXPECT_NE(Refusal(block).find("its format 4 is not a batch's"), std::string::npos);
  EXPECT_THROW(DecodeBlockResult(bytes), std::invalid_argument);
  // The layout: u32 format, varint blocks (3: one byte), ...
  constexpr std::size_t kBlocks = 4;
  std::string no_blocks = bytes;
  no_blocks[kBlocks] = 0;
  EXPECT_NE(Refusal(no_blocks).find("no blocks"), std::string::npos);
  std::string many_blocks = bytes.substr(0, kBlocks);
  PutVarint(std::uint64_t{1} << 40, many_blocks);
  many_blocks += bytes.substr(kBlocks + 1);
  EXPECT_NE(Refusal(many_blocks).find("ends inside its blocks' moments"),
            std::string::npos);
  // ... then the blocks' moments before the records: per block 2 x 24 of the sensors
  // and 2 x 2 of the cells, each a one-byte count (< 128) and two f64.
  constexpr std::size_t kMomentBytes = 17, kMomentsPerBlock = 52, kRecordBytes = 92;
  const std::size_t records = 1 + kRecordBytes;  // varint 1, one record
  const std::size_t first_moment =
      bytes.size() - records - 3 * kMomentsPerBlock * kMomentBytes;
  ASSERT_EQ(static_cast<int>(bytes[first_moment]), 17);  // block 0's trials, converged
  // One more in the first block's first count: the counts no longer add up.
  std::string more = bytes;
  more[first_moment] = 18;
  EXPECT_NE(Refusal(more).find("the moments do not count the converged fits"),
            std::string::npos);
  // Its mean made NaN, the sum of squares negative.
  const double nan = std::numeric_limits<double>::quiet_NaN(), negative = -1.0;
  std::string nan_mean = bytes;
  std::memcpy(nan_mean.data() + first_moment + 1, &nan, sizeof nan);
  EXPECT_NE(Refusal(nan_mean).find("not finite"), std::string::npos);
  std::string negative_m2 = bytes;
  std::memcpy(negative_m2.data() + first_moment + 9, &negative, sizeof negative);
  EXPECT_NE(Refusal(negative_m2).find("negative"), std::string::npos);
}

TEST(BlockBatch, RefusesMomentsThatDoNotFitItsBlocks) {
  BlockResult batch = BatchOf(SomeBlocks(false), 0, 3);
  batch.blocks = 4;
  StudyAccumulator into;
  EXPECT_THROW(MergeBlockResult(into, batch), std::invalid_argument);
  batch.blocks = 3;
  batch.block_moments.pop_back();
  EXPECT_THROW(MergeBlockResult(into, batch), std::invalid_argument);
  std::string bytes;
  EXPECT_THROW(AppendBatchResult(batch, 2, bytes), std::invalid_argument);
  // Blocks of other navigation cells do not make a batch.
  BatchBuilder mixed;
  mixed.Add(SomeBlock(1, 5, false, 2, 2));
  EXPECT_THROW(mixed.Add(SomeBlock(2, 5, false, 2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments
