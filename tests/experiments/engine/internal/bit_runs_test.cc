// SPDX-License-Identifier: BSD-3-Clause
// A histogram's bins kept as block format 4's bit runs (internal/bit_runs.h): they
// give back every bin and count, at the boundaries of their bytes and words too, add
// into dense counts as the bins do, refuse damaged bits, and a sketch holding them
// is the sketch they were written from in every use.
#include "experiments/engine/internal/bit_runs.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiments/engine/internal/sketch_codec.h"
#include "experiments/engine/quantile_sketch.h"
#include "tests/experiments/engine/sketch_checks.h"

namespace mpcal::experiments {
namespace {

using Bin = QuantileSketch::Bin;

// The layout's bytes after its layout byte (sketch_codec.h), written bit by bit: the
// span, the bitmap, then per bin c - 1 one-bits and a zero-bit, zero-padded.
std::string RunsBytes(const std::vector<Bin>& bins) {
  const auto span = static_cast<std::size_t>(bins.back().index - bins.front().index);
  std::string out;
  PutVarint(span, out);
  std::vector<bool> bits(8 * (span / 8 + 1), false);
  for (const Bin& b : bins)
    bits[static_cast<std::size_t>(b.index - bins.front().index)] = true;
  for (const Bin& b : bins) {
    for (std::int64_t k = 1; k < b.count; ++k) bits.push_back(true);
    bits.push_back(false);
  }
  while (bits.size() % 8 != 0) bits.push_back(false);
  for (std::size_t at = 0; at < bits.size(); at += 8) {
    unsigned byte = 0;
    for (unsigned j = 0; j < 8; ++j) byte |= (bits[at + j] ? 1u : 0u) << j;
    out.push_back(static_cast<char>(byte));
  }
  return out;
}

BitRuns TakeRuns(const std::string& bytes, const std::vector<Bin>& bins,
                 std::string_view* rest = nullptr) {
  std::string_view in = bytes;
  BitRuns runs = BitRuns::Take(in, bins.size(), bins.front().index);
  if (rest != nullptr) *rest = in;
  return runs;
}

std::vector<Bin> BinsOf(const BitRuns& runs) {
  std::vector<Bin> out = {{-7, 3}};  // appended to what is there
  runs.AppendTo(out);
  EXPECT_EQ(out.front(), (Bin{-7, 3}));
  out.erase(out.begin());
  return out;
}

// Bins at `offsets` from bin 100, each of count `count(k)` for the k-th.
template <class Count>
std::vector<Bin> BinsAt(const std::vector<int>& offsets, Count count) {
  std::vector<Bin> bins;
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    bins.push_back({100 + offsets[k], count(k)});
  }
  return bins;
}

std::vector<int> Range(int n) {
  std::vector<int> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) out[static_cast<std::size_t>(k)] = k;
  return out;
}

// Cases at every boundary of the two streams: a block's bins; one bin; bins at the
// ends of the bitmap's words (bits 63, 64, 127, 128) and a word of 64 bins; counts
// that end a byte or a word of the counts exactly (64 bins of 1: 64 bits), and a
// count whose run of ones crosses several words; the lowest and highest bins.
std::vector<std::vector<Bin>> Cases() {
  const auto one = [](std::size_t) { return std::int64_t{1}; };
  return {
      BlockSketch(256, 1).bins(),
      BlockSketch(256, 2).bins(),
      BlockSketch(5, 3).bins(),
      BinsAt({0}, one),
      BinsAt({0}, [](std::size_t) { return std::int64_t{8}; }),
      BinsAt({0, 63}, one),
      BinsAt({0, 64}, one),
      BinsAt({0, 64, 127, 128}, one),
      BinsAt(Range(64), one),
      BinsAt(Range(65), [](std::size_t k) { return std::int64_t{k == 64 ? 70 : 1}; }),
      BinsAt({0, 5, 9}, [](std::size_t k) { return std::int64_t{k == 1 ? 200 : 1}; }),
      BinsAt(Range(200), [](std::size_t k) { return std::int64_t(1 + k % 3); }),
      {{QuantileSketch::kMinBinIndex, 1}, {QuantileSketch::kMinBinIndex + 7, 2}},
      {{QuantileSketch::kMaxBinIndex - 64, 3}, {QuantileSketch::kMaxBinIndex, 1}},
  };
}

TEST(BitRuns, GiveBackEveryBinAndCountAtEveryBoundary) {
  for (const std::vector<Bin>& bins : Cases()) {
    SCOPED_TRACE("bins " + std::to_string(bins.size()) + " from " +
                 std::to_string(bins.front().index));
    std::string_view rest;
    const std::string bytes = RunsBytes(bins) + "rest";
    const BitRuns runs = TakeRuns(bytes, bins, &rest);
    EXPECT_EQ(rest, "rest");
    EXPECT_EQ(BinsOf(runs), bins);
    EXPECT_EQ(runs.first(), bins.front().index);
    EXPECT_EQ(runs.last(), bins.back().index);
    std::int64_t total = 0;
    for (const Bin& b : bins) total += b.count;
    EXPECT_EQ(runs.total(), total);
  }
}

// Added into counts that already hold some, each bin's count lands on its offset
// and nothing else changes.
TEST(BitRuns, AddIntoDenseCountsAsTheirBins) {
  for (const std::vector<Bin>& bins : Cases()) {
    const BitRuns runs = TakeRuns(RunsBytes(bins), bins);
    const auto size = static_cast<std::size_t>(runs.last() - runs.first()) + 3;
    std::vector<std::int64_t> counts(size), expected(size);
    for (std::size_t j = 0; j < size; ++j) counts[j] = expected[j] = 5 * j % 7;
    for (const Bin& b : bins) {
      expected[static_cast<std::size_t>(b.index - runs.first()) + 1] += b.count;
    }
    runs.AddTo(counts.data() + 1);
    EXPECT_EQ(counts, expected) << bins.size() << " bins";
  }
}

std::string Refusal(const std::string& bytes, std::uint64_t bins, std::int64_t first) {
  std::string_view in = bytes;
  try {
    BitRuns::Take(in, bins, first);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

// What sketch_codec_test refuses of a block's sketch, here where the words end: cut
// anywhere; the bitmap's lowest bit clear, or a bit beyond its span; one bin more or
// fewer than said; a one-bit in any place of the padding; a span past the top bin.
TEST(BitRuns, RefuseDamagedBitsSayingWhy) {
  for (const std::vector<Bin>& bins : Cases()) {
    SCOPED_TRACE(std::to_string(bins.size()) + " bins");
    const std::string bytes = RunsBytes(bins);
    const std::int64_t first = bins.front().index;
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
      EXPECT_NE(Refusal(bytes.substr(0, cut), bins.size(), first).find("ends inside"),
                std::string::npos)
          << cut << " of " << bytes.size();
    }
    EXPECT_NE(Refusal(bytes, bins.size() + 1, first).find("fewer bins than it says"),
              std::string::npos);
    if (bins.size() > 1) {
      EXPECT_NE(Refusal(bytes, bins.size() - 1, first).find("more bins than it says"),
                std::string::npos);
    }
    const std::size_t map_at =
        VarintBytes(static_cast<std::uint64_t>(bins.back().index - first));
    const auto span = static_cast<std::size_t>(bins.back().index - first);
    if (bins.size() == 1 || bins[1].index != first + 1) {
      // Bit 0 moved up one: as many bins, the lowest not where it is said to be.
      std::string moved = bytes;
      moved[map_at] = static_cast<char>((moved[map_at] & ~1) | 2);
      EXPECT_NE(Refusal(moved, bins.size(), first).find("span does not end"),
                std::string::npos);
    }
    if (span % 8 != 7) {
      // The top bit moved past the span, within its byte.
      std::string past = bytes;
      const std::size_t top = map_at + span / 8;
      past[top] = static_cast<char>(past[top] ^ (3 << (span % 8)));
      EXPECT_NE(Refusal(past, bins.size(), first).find("span does not end"),
                std::string::npos);
    }
    std::int64_t total = 0;
    for (const Bin& b : bins) total += b.count;
    const auto padding = static_cast<int>((8 - total % 8) % 8);
    for (int p = 0; p < padding; ++p) {
      std::string padded = bytes;
      padded.back() = static_cast<char>(padded.back() | (0x80 >> p));
      EXPECT_NE(Refusal(padded, bins.size(), first).find("not zero"), std::string::npos)
          << p;
    }
  }
  // From the bin below the top, a span of 2 (bits 0 and 2 set: two bins).
  const std::string beyond = std::string(1, '\x02') + '\x05' + '\x00';
  EXPECT_NE(
      Refusal(beyond, 2, QuantileSketch::kMaxBinIndex - 1).find("span out of range"),
      std::string::npos);
}

// A block's sketch as rank 0 reads it (its bins in bit runs): the sketch it came
// from merged into a dense run, merged into, added to, merged into itself, its
// quantiles, its bins and ==; and a total past 2^53 with its zeros refused.
TEST(BitRuns, ASketchOfThemActsAsTheOneItCameFrom) {
  const QuantileSketch block = BlockSketch(256, 9);
  std::string bytes;
  AppendSketch(block, bytes);
  std::string_view in = bytes;
  const QuantileSketch read = TakeSketch(in);
  ExpectActsAsTheSketch(read, block, BlockSketch(3000, 10));
  const std::vector<Bin> two = {{0, 2}};
  const std::string runs_bytes = RunsBytes(two);
  EXPECT_EQ(QuantileSketch::FromBitRuns({}, QuantileSketch::kMaxCount - 2,
                                        TakeRuns(runs_bytes, two))
                .count(),
            QuantileSketch::kMaxCount);
  try {
    QuantileSketch::FromBitRuns({}, QuantileSketch::kMaxCount - 1,
                                TakeRuns(runs_bytes, two));
    ADD_FAILURE() << "a total past 2^53 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds 2^53"), std::string::npos);
  }
}

}  // namespace
}  // namespace mpcal::experiments
