// A block's result as bytes (block_codec.h): read back bit for bit, and refused,
// with a reason, when cut short, padded or inconsistent.
#include "experiments/engine/block_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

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

TEST(BlockCodec, ReadsBackEveryBit) {
  const BlockResult block = SomeBlock();
  std::string bytes;
  AppendBlockResult(block, 2, bytes);
  const BlockResult back = DecodeBlockResult(bytes);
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

// The gyroscope by integration's frame rotation moments travel behind a flag in the
// sensor word: a block without them has the sensor count and the sketches' flag
// alone, one with them reads back bit for bit.
TEST(BlockCodec, FrameRotationMomentsTravelBehindTheirFlag) {
  BlockResult block = SomeBlock();
  std::string plain;
  AppendBlockResult(block, 2, plain);
  std::uint32_t word = 0;
  std::memcpy(&word, plain.data(), sizeof word);
  EXPECT_EQ(word, 2u | kSketchFlag);
  for (int trial = 0; trial < 2; ++trial) {  // sensor 1's two converged fits
    block.accumulator.sensors[1].AddFrameRotation(
        Eigen::Vector3d(std::nextafter(0.01, 1.0), -0.02 * trial, 1e-3 / 3.0));
  }
  std::string bytes;
  AppendBlockResult(block, 2, bytes);
  std::memcpy(&word, bytes.data(), sizeof word);
  EXPECT_EQ(word, 2u | kFrameRotationFlag | kSketchFlag);
  const BlockResult back = DecodeBlockResult(bytes);
  for (std::size_t s = 0; s < 2; ++s) {
    const SensorAccumulator& a = block.accumulator.sensors[s];
    const SensorAccumulator& b = back.accumulator.sensors[s];
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(a.frame_rotation_error[k].count, b.frame_rotation_error[k].count);
      EXPECT_TRUE(
          SameBits(a.frame_rotation_error[k].mean, b.frame_rotation_error[k].mean));
      EXPECT_TRUE(SameBits(a.frame_rotation_squared_error[k].m2,
                           b.frame_rotation_squared_error[k].m2));
    }
  }
  // Moments of fewer fits than converged are refused, as the others are.
  block.accumulator.sensors[1].frame_rotation_error[0].count = 1;
  bytes.clear();
  AppendBlockResult(block, 2, bytes);
  EXPECT_THROW(DecodeBlockResult(bytes), std::invalid_argument);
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
  std::uint32_t word = 0;
  std::memcpy(&word, bytes.data(), sizeof word);
  EXPECT_EQ(word, 2u | kSketchFlag);
  const BlockResult back = DecodeBlockResult(bytes);
  for (std::size_t s = 0; s < 2; ++s) {
    const SensorAccumulator& a = block.accumulator.sensors[s];
    const SensorAccumulator& b = back.accumulator.sensors[s];
    EXPECT_EQ(a.abs_error, b.abs_error);
    EXPECT_EQ(a.within_spec, b.within_spec);
    EXPECT_EQ(a.all_within_spec, b.all_within_spec);
  }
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
  std::memcpy(&word, bytes.data(), sizeof word);
  EXPECT_EQ(word, 1u | kSketchFlag | kNavigationFlag);
  const BlockResult cells = DecodeBlockResult(bytes);
  ASSERT_EQ(cells.accumulator.navigation.size(), 3u);
  EXPECT_FALSE(cells.accumulator.navigation[1].sketch.exact());
  for (std::size_t c = 0; c < 3; ++c) {
    const MagnitudeStatistics& a = block.accumulator.navigation[c];
    const MagnitudeStatistics& b = cells.accumulator.navigation[c];
    EXPECT_EQ(a.sketch, b.sketch);
    EXPECT_TRUE(SameBits(a.moments.m2, b.moments.m2));
    EXPECT_TRUE(SameBits(a.squared.mean, b.squared.mean));
  }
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
  // One sensor said where two are encoded: the bytes no longer line up.
  std::string one_sensor = bytes;
  one_sensor[0] = 1;
  EXPECT_EQ(Refusal(one_sensor).find("(accepted)"), std::string::npos);
  std::string three_sensors = bytes;
  three_sensors[0] = 3;
  EXPECT_NE(Refusal(three_sensors).find("3 sensors"), std::string::npos);
  // The trials (after the u32 sensor count) made 4: the fits no longer add up.
  std::string more_trials = bytes;
  more_trials[4] = 4;
  EXPECT_NE(Refusal(more_trials).find("fits and trials disagree"), std::string::npos);
  // The first mean (after the count of the first moments) made NaN.
  std::string nan_mean = bytes;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(nan_mean.data() + 4 + 8 + 8, &nan, sizeof nan);
  EXPECT_NE(Refusal(nan_mean).find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments
