// SPDX-License-Identifier: BSD-3-Clause
// A block's result as bytes (block_codec.h): read back bit for bit, and refused,
// with a reason, when cut short, padded or inconsistent.
#include "experiments/engine/block_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "experiments/engine/internal/sketch_codec.h"
#include "tests/experiments/engine/filled_state.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments {
namespace {

// A block of 3 trials of 2 sensors: sensor 0 converged 3 times, sensor 1 twice (one
// fit diverged), with the records of every fit and values no decimal text keeps.
BlockResult SomeBlock() {
  BlockResult r;
  r.accumulator.trials = 3;
  estimators::ParamVector truth = estimators::ParamVector::Zero();
  for (int trial = 0; trial < 3; ++trial) {
    for (int s = 0; s < 2; ++s) {
      estimators::Estimate e;
      e.status = (s == 1 && trial == 2) ? estimators::Status::kDiverged
                                        : estimators::Status::kConverged;
      e.iterations = 2 + trial;
      for (int j = 0; j < estimators::kNumParams; ++j) {
        e.xi[j] = std::nextafter(0.1 * (j + 1) + trial, 1.0) / 3.0;
      }
      r.accumulator.sensors[static_cast<std::size_t>(s)].Add(e, truth);
      r.records.push_back({trial, s, e.status, e.iterations, e.xi});
    }
  }
  return r;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool SameRecords(const std::vector<TrialRecord>& a, const std::vector<TrialRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].trial != b[k].trial || a[k].sensor != b[k].sensor ||
        a[k].status != b[k].status || a[k].iterations != b[k].iterations) {
      return false;
    }
    for (int j = 0; j < estimators::kNumParams; ++j) {
      if (!SameBits(a[k].xi[j], b[k].xi[j])) return false;
    }
  }
  return true;
}

TEST(BlockCodec, ReadsBackEveryBit) {
  const BlockResult block = SomeBlock();
  std::string bytes;
  AppendBlockResult(block, 2, bytes);
  const BlockResult back = DecodeBlockResult(bytes);
  EXPECT_EQ(back.accumulator, block.accumulator);
  EXPECT_EQ(back.accumulator.trials, 3);
  for (std::size_t s = 0; s < 2; ++s) {
    const SensorAccumulator& a = block.accumulator.sensors[s];
    const SensorAccumulator& b = back.accumulator.sensors[s];
    EXPECT_EQ(a.status_count, b.status_count);
    EXPECT_EQ(a.iteration_count, b.iteration_count);
    for (std::size_t j = 0; j < a.error.size(); ++j) {
      EXPECT_EQ(a.error[j].count, b.error[j].count);
      EXPECT_TRUE(SameBits(a.error[j].mean, b.error[j].mean));
      EXPECT_TRUE(SameBits(a.error[j].m2, b.error[j].m2));
      EXPECT_TRUE(SameBits(a.squared_error[j].m2, b.squared_error[j].m2));
    }
  }
  ASSERT_EQ(back.records.size(), block.records.size());
  for (std::size_t k = 0; k < block.records.size(); ++k) {
    EXPECT_EQ(back.records[k].trial, block.records[k].trial);
    EXPECT_EQ(back.records[k].sensor, block.records[k].sensor);
    EXPECT_EQ(back.records[k].status, block.records[k].status);
    EXPECT_EQ(back.records[k].iterations, block.records[k].iterations);
    for (int j = 0; j < estimators::kNumParams; ++j) {
      EXPECT_TRUE(SameBits(back.records[k].xi[j], block.records[k].xi[j]));
    }
  }
}

// Every block begins with the format version, whatever it holds; the frame
// rotation's moments of the gyroscope by integration read back bit for bit (==
// compares the doubles' bits).
TEST(BlockCodec, FrameRotationMomentsReadBack) {
  BlockResult block = SomeBlock();
  for (int trial = 0; trial < 2; ++trial) {  // sensor 1's two converged fits
    block.accumulator.sensors[1].AddFrameRotation(
        Eigen::Vector3d(std::nextafter(0.01, 1.0), -0.02 * trial, 1e-3 / 3.0));
  }
  std::string bytes;
  AppendBlockResult(block, 2, bytes);
  std::uint32_t word = 0;
  std::memcpy(&word, bytes.data(), sizeof word);
  EXPECT_EQ(word, kBlockFormatVersion);
  EXPECT_EQ(DecodeBlockResult(bytes).accumulator, block.accumulator);
  // Moments of fewer fits than converged are refused, as the others are.
  block.accumulator.sensors[1].frame_rotation_error[0].count = 1;
  bytes.clear();
  AppendBlockResult(block, 2, bytes);
  EXPECT_THROW(DecodeBlockResult(bytes), std::invalid_argument);
}

// Every field of the list, each holding something (sketches in both forms, the
// frame rotation, the yield, cells), reads back equal: the whole state, ==.
TEST(BlockCodec, EveryFieldReadsBack) {
  const BlockResult block{testing::FilledState(), {}};
  ASSERT_FALSE(block.accumulator.sensors[0].abs_error[0].exact());
  std::string bytes;
  AppendBlockResult(block, 2, bytes);
  EXPECT_EQ(DecodeBlockResult(bytes).accumulator, block.accumulator);
}

// The message of the std::invalid_argument that decoding `bytes` throws.
std::string Refusal(const std::string& bytes) {
  try {
    DecodeBlockResult(bytes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

// The sketches, the within-spec counts and the navigation cells read back equal
// (==: the same multiset of the same bits), past the sketch's exact capacity too.
TEST(BlockCodec, SketchesYieldAndNavigationReadBack) {
  BlockResult block = SomeBlock();
  block.accumulator.sensors[0].within_spec[3] = 2;
  block.accumulator.sensors[0].all_within_spec = 1;
  std::string bytes;
  AppendBlockResult(block, 2, bytes);
  EXPECT_EQ(DecodeBlockResult(bytes).accumulator, block.accumulator);
  // Navigation cells of 2000 trials (no sensor fits: a sensor counts none or all):
  // cell 0 exact, cell 1 a histogram, cell 2 empty.
  block = BlockResult{};
  block.accumulator.trials = 2000;
  block.accumulator.navigation.resize(3);
  for (int k = 0; k < 2000; ++k) {
    block.accumulator.navigation[k < 5 ? 0 : 1].Add(std::nextafter(k * 0.1, 1e9) / 3.0);
  }
  bytes.clear();
  AppendBlockResult(block, 1, bytes);
  const BlockResult cells = DecodeBlockResult(bytes);
  ASSERT_EQ(cells.accumulator.navigation.size(), 3u);
  EXPECT_FALSE(cells.accumulator.navigation[1].sketch.exact());
  EXPECT_EQ(cells.accumulator, block.accumulator);
  // A cell whose sketch counts other than its moments is refused.
  block.accumulator.navigation[0].sketch.Add(1.0);
  bytes.clear();
  AppendBlockResult(block, 1, bytes);
  EXPECT_NE(Refusal(bytes).find("sketch does not count"), std::string::npos);
}

TEST(BlockCodec, RefusesDamagedBytesSayingWhy) {
  std::string bytes;
  AppendBlockResult(SomeBlock(), 2, bytes);
  for (std::size_t cut :
       {std::size_t{0}, std::size_t{3}, std::size_t{100}, bytes.size() - 1}) {
    EXPECT_NE(Refusal(bytes.substr(0, cut)).find("invalid"), std::string::npos) << cut;
  }
  EXPECT_NE(Refusal(bytes + "x").find("length"), std::string::npos);
  // Another format version (5), or none the release before wrote (a sensor word
  // of 3 sensors).
  std::string version_5 = bytes;
  version_5[0] = 5;
  EXPECT_NE(
      Refusal(version_5).find("its format 5 is neither version 4 nor 3 nor release 0.1"),
      std::string::npos);
  // The layout: u32 version, varint trials (3: one byte), varint sensors, then sensor
  // 0's first moments: varint count (3), f64 mean.
  constexpr std::size_t kTrials = 4, kSensors = 5, kFirstMean = 7;
  // One sensor said where two are encoded: the bytes no longer line up.
  std::string one_sensor = bytes;
  one_sensor[kSensors] = 1;
  EXPECT_EQ(Refusal(one_sensor).find("(accepted)"), std::string::npos);
  std::string three_sensors = bytes;
  three_sensors[kSensors] = 3;
  EXPECT_NE(Refusal(three_sensors).find("3 sensors"), std::string::npos);
  // The trials made 4: the fits no longer add up.
  std::string more_trials = bytes;
  more_trials[kTrials] = 4;
  EXPECT_NE(Refusal(more_trials).find("fits and trials disagree"), std::string::npos);
  // The first mean made NaN.
  std::string nan_mean = bytes;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(nan_mean.data() + kFirstMean, &nan, sizeof nan);
  EXPECT_NE(Refusal(nan_mean).find("not finite"), std::string::npos);
  // A list of cells longer than its bytes could hold: refused before it is made.
  // The end of a block of one empty cell: varint cells (1), the cell (two moments
  // of a varint count and two f64, a sketch of three zero varints), varint records.
  constexpr std::size_t kEmptyCellBytes = 2 * 17 + 3;
  StudyAccumulator cells;
  cells.navigation.resize(1);
  std::string one_cell;
  AppendBlockResult({cells, {}}, 1, one_cell);
  const std::size_t count_at = one_cell.size() - 1 - kEmptyCellBytes - 1;
  ASSERT_EQ(one_cell[count_at], 1);
  std::string claimed = one_cell.substr(0, count_at);
  PutVarint(std::uint64_t{1} << 60, claimed);
  claimed += one_cell.substr(count_at + 1);
  EXPECT_NE(Refusal(claimed).find("it ends inside navigation"), std::string::npos);
  // A count beyond 2^53, and a varint beyond 64 bits (ten bytes of 0xFF, then 0x01).
  std::string big_trials = bytes.substr(0, kTrials);
  PutVarint((std::uint64_t{1} << 53) + 1, big_trials);
  big_trials += bytes.substr(kTrials + 1);
  EXPECT_NE(Refusal(big_trials).find("trials out of range"), std::string::npos);
  const std::string too_long = bytes.substr(0, kTrials) + std::string(10, '\xFF') +
                               '\x01' + bytes.substr(kTrials + 1);
  EXPECT_NE(Refusal(too_long).find("it ends inside trials"), std::string::npos);
}

// The encodings release 0.1 wrote, with a sensor word where a version now is
// (tests/experiments/data/release_0_1/: block 0 of each study's shard; the state
// they hold is checked against the engine's in
// tests/experiments/studies/previous_release_test.cc): each decodes, holds the parts
// its study has, and reads back as the same block once written in this version.
TEST(BlockCodec, ReadsTheEncodingsOfRelease01) {
  struct Fixture {
    const char* study;
    std::int64_t trials;
    int sensors;
    std::size_t records;
  };
  const Fixture fixtures[] = {{"two_sensors", 8, 2, 16}, {"one_sensor", 10, 1, 0},
                              {"sweep", 10, 2, 20},      {"integration", 2, 2, 0},
                              {"population", 8, 2, 0},   {"binned", 1100, 1, 0}};
  const std::filesystem::path root =
      std::filesystem::path(MPCAL_SOURCE_DIR) / "tests/experiments/data/release_0_1";
  for (const Fixture& f : fixtures) {
    SCOPED_TRACE(f.study);
    const std::string bytes = testing::ReadFile(root / f.study / "block_0.bin");
    ASSERT_FALSE(bytes.empty());
    std::uint32_t word = 0;
    std::memcpy(&word, bytes.data(), sizeof word);
    EXPECT_EQ(word & 0xFF, static_cast<std::uint32_t>(f.sensors));  // no version
    const BlockResult block = DecodeBlockResult(bytes);
    const StudyAccumulator& a = block.accumulator;
    EXPECT_EQ(a.trials, f.trials);
    EXPECT_EQ(block.records.size(), f.records);
    EXPECT_EQ(a.sensors[0].ok() + a.sensors[0].failed(), f.trials);
    EXPECT_EQ(a.sensors[1].ok() + a.sensors[1].failed(), f.sensors == 2 ? f.trials : 0);
    EXPECT_EQ(a.sensors[0].abs_error[0].count(), a.sensors[0].ok());
    EXPECT_EQ(a.sensors[1].has_frame_rotation(), f.study == std::string("integration"));
    EXPECT_EQ(!a.navigation.empty(), f.study == std::string("population"));
    EXPECT_EQ(a.sensors[0].within_spec[0] > 0, f.study == std::string("population"));
    EXPECT_EQ(a.sensors[0].abs_error[0].exact(), f.study != std::string("binned"));
    std::string again;
    AppendBlockResult(block, f.sensors, again);
    const BlockResult back = DecodeBlockResult(again);
    EXPECT_EQ(back.accumulator, block.accumulator);
    EXPECT_TRUE(SameRecords(back.records, block.records));
  }
}

}  // namespace
}  // namespace mpcal::experiments
