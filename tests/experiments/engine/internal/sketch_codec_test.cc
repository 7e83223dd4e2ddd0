// SPDX-License-Identifier: BSD-3-Clause
// A sketch as bytes in block format 4 (internal/sketch_codec.h): every form reads
// back as itself in the shorter layout, a block's sketch takes what the layout says,
// and damaged bytes are refused with a reason.
#include "experiments/engine/internal/sketch_codec.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/experiments/engine/sketch_checks.h"

namespace mpcal::experiments {
namespace {

using Bin = QuantileSketch::Bin;

std::string Encoded(const QuantileSketch& q) {
  std::string bytes;
  AppendSketch(q, bytes);
  return bytes;
}

// The message of the std::invalid_argument reading `bytes` throws, or "(accepted)".
std::string Refusal(const std::string& bytes) {
  std::string_view in = bytes;
  try {
    TakeSketch(in);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

// The layout byte of an encoding of no exact values and no zeros.
SketchLayout LayoutOf(const std::string& bytes, const QuantileSketch& q) {
  const std::size_t at = 2 + VarintBytes(q.bins().size()) +
                         VarintBytes(static_cast<std::uint64_t>(
                             q.bins().front().index - QuantileSketch::kMinBinIndex));
  return static_cast<SketchLayout>(bytes[at]);
}

TEST(SketchCodec, VarintsReadBackAndRefuseWhatIsCutOrTooLong) {
  for (const std::uint64_t v :
       {std::uint64_t{0}, std::uint64_t{127}, std::uint64_t{128}, std::uint64_t{1} << 53,
        std::numeric_limits<std::uint64_t>::max()}) {
    std::string bytes;
    PutVarint(v, bytes);
    EXPECT_EQ(bytes.size(), VarintBytes(v)) << v;
    std::string_view in = bytes;
    std::uint64_t back = 0;
    ASSERT_TRUE(TakeVarint(in, back)) << v;
    EXPECT_EQ(back, v);
    EXPECT_TRUE(in.empty());
    std::string_view cut = std::string_view(bytes).substr(0, bytes.size() - 1);
    EXPECT_FALSE(TakeVarint(cut, back)) << v;
    EXPECT_EQ(cut.size(), bytes.size() - 1);  // left as it was
  }
  // 2^64 (bit 64 set) and an eleventh byte do not fit 64 bits.
  for (const std::string& bytes :
       {std::string(9, '\x80') + '\x02', std::string(10, '\xFF') + '\x01'}) {
    std::string_view in = bytes;
    std::uint64_t value = 0;
    EXPECT_FALSE(TakeVarint(in, value));
  }
}

// Every form: empty, exact values, zeros only, a block's sparse bins, a dense
// histogram of large counts, every bin of the range holding one value, and the two
// extreme bins alone. Each reads back as itself, taking all its bytes.
TEST(SketchCodec, EveryFormReadsBackInTheShorterLayout) {
  QuantileSketch exact;
  for (const double v : {0.0, 1e-300, 0.25, 3.0, 1e300}) exact.Add(v);
  QuantileSketch dense = BlockSketch(20000, 3);
  dense.Merge(BlockSketch(20000, 4));
  std::vector<Bin> every;
  for (std::int32_t i = QuantileSketch::kMinBinIndex; i <= QuantileSketch::kMaxBinIndex;
       ++i) {
    every.push_back({i, 1});
  }
  const std::vector<Bin> extremes = {{QuantileSketch::kMinBinIndex, 1},
                                     {QuantileSketch::kMaxBinIndex, 2}};
  const struct {
    const char* name;
    QuantileSketch sketch;
  } cases[] = {
      {"empty", QuantileSketch{}},
      {"exact", exact},
      {"zeros only", QuantileSketch::FromParts({}, 7, {})},
      {"a block's", BlockSketch(256, 1)},
      {"dense", dense},
      {"every bin", QuantileSketch::FromParts({}, 0, every)},
      {"the extremes", QuantileSketch::FromParts({}, 3, extremes)},
      {"counts near 2^53",
       QuantileSketch::FromParts({}, 0, {{-5, QuantileSketch::kMaxCount - 1}, {9, 1}})},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string bytes = Encoded(c.sketch) + "rest";
    std::string_view in = bytes;
    const QuantileSketch back = TakeSketch(in);
    EXPECT_EQ(back, c.sketch);
    EXPECT_EQ(back.bins(), c.sketch.bins());
    EXPECT_EQ(in, "rest");
  }
  // A span of few values, or large counts, in gaps and counts; many bins of small
  // counts close together in bits.
  EXPECT_EQ(LayoutOf(Encoded(cases[6].sketch), cases[6].sketch),
            SketchLayout::kGapsAndCounts);
  EXPECT_EQ(LayoutOf(Encoded(cases[7].sketch), cases[7].sketch),
            SketchLayout::kGapsAndCounts);
  EXPECT_EQ(LayoutOf(Encoded(dense), dense), SketchLayout::kGapsAndCounts);
  EXPECT_EQ(LayoutOf(Encoded(cases[5].sketch), cases[5].sketch), SketchLayout::kBitRuns);
}

// A block's sketch of 256 values takes the bits of its layout: the bitmap of its
// span and 256 count bits (one a value), under a sixth of format 3's 12 bytes a bin.
TEST(SketchCodec, ABlocksSketchTakesItsSpanAndOneBitAValue) {
  for (const std::uint64_t seed : {1, 2, 3}) {
    const QuantileSketch q = BlockSketch(256, seed);
    const std::vector<Bin>& bins = q.bins();
    const auto span = static_cast<std::uint64_t>(bins.back().index - bins.front().index);
    const std::size_t expected = 1 + 1 + VarintBytes(bins.size()) +
                                 VarintBytes(static_cast<std::uint64_t>(
                                     bins.front().index - QuantileSketch::kMinBinIndex)) +
                                 1 + VarintBytes(span) + span / 8 + 1 + 256 / 8;
    const std::string bytes = Encoded(q);
    EXPECT_EQ(LayoutOf(bytes, q), SketchLayout::kBitRuns) << seed;
    EXPECT_EQ(bytes.size(), expected) << seed;
    EXPECT_LT(bytes.size(), 12 * bins.size() / 6) << seed;
  }
}

TEST(SketchCodec, RefusesDamagedBytesSayingWhy) {
  // 250 values: 250 count bits, so the last byte has 6 bits of padding.
  const QuantileSketch block = BlockSketch(250, 5);
  const QuantileSketch extremes = QuantileSketch::FromParts(
      {}, 0, {{QuantileSketch::kMinBinIndex, 1}, {QuantileSketch::kMaxBinIndex, 1}});
  // Cut anywhere, in either layout and among exact values.
  QuantileSketch exact;
  for (const double v : {0.5, 1.0, 2.0}) exact.Add(v);
  for (const QuantileSketch& q : {block, extremes, BlockSketch(5, 6), exact}) {
    const std::string bytes = Encoded(q);
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
      EXPECT_NE(Refusal(bytes.substr(0, cut)).find("ends inside"), std::string::npos)
          << cut << " of " << bytes.size();
    }
  }
  const std::string bytes = Encoded(block);
  const std::size_t layout_at =
      2 + VarintBytes(block.bins().size()) +
      VarintBytes(static_cast<std::uint64_t>(block.bins().front().index -
                                             QuantileSketch::kMinBinIndex));
  std::string unknown = bytes;
  unknown[layout_at] = 2;
  EXPECT_NE(Refusal(unknown).find("layout 2 is unknown"), std::string::npos);
  // The bin count one more or one less than the bitmap holds.
  for (const std::size_t bins : {block.bins().size() - 1, block.bins().size() + 1}) {
    std::string other(2, '\0');  // no exact values, no zeros
    PutVarint(bins, other);
    other += bytes.substr(2 + VarintBytes(block.bins().size()));
    EXPECT_NE(Refusal(other).find("bins than it says"), std::string::npos) << bins;
  }
  // The span one longer (its last bit not set) or, where that would take another
  // byte of bitmap, one shorter (the highest bin's bit beyond it).
  const std::size_t span_at = layout_at + 1;
  const auto span =
      static_cast<std::uint64_t>(block.bins().back().index - block.bins().front().index);
  std::string other_span = bytes.substr(0, span_at);
  PutVarint(span % 8 == 7 ? span - 1 : span + 1, other_span);
  other_span += bytes.substr(span_at + VarintBytes(span));
  EXPECT_NE(Refusal(other_span).find("span does not end"), std::string::npos);
  // A one-bit in the padding after the last count.
  std::string padded = bytes;
  padded.back() = static_cast<char>(padded.back() | 0x80);
  EXPECT_NE(Refusal(padded).find("not zero"), std::string::npos);
  // The lowest bin beyond the range, and a gap past the highest bin.
  std::string lowest = std::string(2, '\0') + '\x01';  // one bin
  PutVarint(QuantileSketch::kMaxBinIndex - QuantileSketch::kMinBinIndex + 1, lowest);
  EXPECT_NE(Refusal(lowest + std::string(2, '\0')).find("lowest bin out of range"),
            std::string::npos);
  // (Its end: the gap kMaxBinIndex - kMinBinIndex - 1 in three bytes, the count 1.)
  std::string past = Encoded(extremes);
  past[past.size() - 4] = static_cast<char>(past[past.size() - 4] + 1);  // the gap + 1
  EXPECT_NE(Refusal(past).find("beyond the highest"), std::string::npos);
  past[past.size() - 2] = static_cast<char>(past[past.size() - 2] + 1);  // + 2^14
  EXPECT_NE(Refusal(past).find("gap out of range"), std::string::npos);
  // What FromParts refuses: exact values out of order, a total beyond 2^53.
  std::string unsorted = "\x02";
  for (const double v : {2.0, 1.0}) {
    unsorted.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  EXPECT_NE(Refusal(unsorted + '\x00' + '\x00').find("sorted"), std::string::npos);
  const std::string beyond =
      Encoded(QuantileSketch::FromParts({}, QuantileSketch::kMaxCount - 1, {{0, 1}}));
  std::string more = beyond;
  more.back() = 1;  // the bin's count 2
  EXPECT_NE(Refusal(more).find("exceeds 2^53"), std::string::npos);
}

}  // namespace
}  // namespace mpcal::experiments
