// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/internal/sketch_codec.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mpcal::experiments {
namespace {

using Bin = QuantileSketch::Bin;
// The largest i - kMinBinIndex of a bin.
constexpr std::int64_t kBinRange =
    std::int64_t{QuantileSketch::kMaxBinIndex} - QuantileSketch::kMinBinIndex;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

// A varint of at most `most`.
std::uint64_t Take(std::string_view& in, std::uint64_t most, const char* what) {
  std::uint64_t value = 0;
  if (!TakeVarint(in, value)) Fail(std::string("it ends inside ") + what);
  if (value > most) Fail(std::string(what) + " out of range");
  return value;
}

// Writes bits least significant first.
class BitWriter {
 public:
  explicit BitWriter(std::string& out) : out_(out) {}
  ~BitWriter() {
    if (used_ > 0) out_.push_back(static_cast<char>(byte_));  // zero-padded
  }
  // `ones` one-bits, then a zero-bit.
  void Run(std::int64_t ones) {
    for (; ones > 0; --ones) Bit(1);
    Bit(0);
  }

 private:
  void Bit(unsigned bit) {
    byte_ |= bit << used_;
    if (++used_ == 8) {
      out_.push_back(static_cast<char>(byte_));
      byte_ = 0;
      used_ = 0;
    }
  }
  std::string& out_;
  unsigned byte_ = 0;
  int used_ = 0;
};

std::size_t GapsAndCountsBytes(const std::vector<Bin>& bins) {
  std::size_t bytes = 0;
  for (std::size_t k = 0; k < bins.size(); ++k) {
    if (k > 0) bytes += VarintBytes(bins[k].index - bins[k - 1].index - 1);
    bytes += VarintBytes(bins[k].count - 1);
  }
  return bytes;
}

std::uint64_t BitRunsBytes(const std::vector<Bin>& bins) {
  const auto span = static_cast<std::uint64_t>(bins.back().index - bins.front().index);
  std::uint64_t count_bits = 0;  // <= 2^53: the total count
  for (const Bin& b : bins) count_bits += static_cast<std::uint64_t>(b.count);
  return VarintBytes(span) + span / 8 + 1 + (count_bits + 7) / 8;
}

void PutGapsAndCounts(const std::vector<Bin>& bins, std::string& out) {
  for (std::size_t k = 0; k < bins.size(); ++k) {
    if (k > 0) PutVarint(bins[k].index - bins[k - 1].index - 1, out);
    PutVarint(bins[k].count - 1, out);
  }
}

void PutBitRuns(const std::vector<Bin>& bins, std::string& out) {
  const std::int32_t first = bins.front().index;
  const auto span = static_cast<std::size_t>(bins.back().index - first);
  PutVarint(span, out);
  const std::size_t map = out.size();
  out.append(span / 8 + 1, '\0');
  for (const Bin& b : bins) {
    const auto j = static_cast<std::size_t>(b.index - first);
    out[map + j / 8] = static_cast<char>(out[map + j / 8] | (1 << (j % 8)));
  }
  BitWriter counts(out);
  for (const Bin& b : bins) counts.Run(b.count - 1);
}

std::vector<Bin> TakeGapsAndCounts(std::string_view& in, std::size_t bins,
                                   std::int64_t first) {
  std::vector<Bin> out;
  out.reserve(bins);
  std::int64_t index = first;
  for (std::size_t k = 0; k < bins; ++k) {
    if (k > 0) index += 1 + static_cast<std::int64_t>(Take(in, kBinRange, "a bin's gap"));
    if (index > QuantileSketch::kMaxBinIndex) Fail("a sketch's bin beyond the highest");
    const auto count = Take(in, QuantileSketch::kMaxCount - 1, "a sketch's bin count");
    out.push_back(
        {static_cast<std::int32_t>(index), static_cast<std::int64_t>(count) + 1});
  }
  return out;
}

}  // namespace

void AppendSketch(const QuantileSketch& sketch, std::string& out) {
  PutVarint(sketch.exact_values().size(), out);
  for (const double v : sketch.exact_values()) {
    char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    out.append(bytes, sizeof v);
  }
  PutVarint(static_cast<std::uint64_t>(sketch.zero_count()), out);
  const std::vector<Bin>& bins = sketch.bins();
  PutVarint(bins.size(), out);
  if (bins.empty()) return;
  PutVarint(static_cast<std::uint64_t>(bins.front().index - QuantileSketch::kMinBinIndex),
            out);
  const bool bit_runs = BitRunsBytes(bins) < GapsAndCountsBytes(bins);
  const SketchLayout layout =
      bit_runs ? SketchLayout::kBitRuns : SketchLayout::kGapsAndCounts;
  out.push_back(static_cast<char>(layout));
  if (bit_runs) {
    PutBitRuns(bins, out);
  } else {
    PutGapsAndCounts(bins, out);
  }
}

QuantileSketch TakeSketch(std::string_view& in) {
  const auto n = Take(in, QuantileSketch::kMaxCount, "a sketch's value count");
  if (n > in.size() / sizeof(double)) Fail("it ends inside a sketch's values");
  std::vector<double> values(static_cast<std::size_t>(n));
  if (n > 0) std::memcpy(values.data(), in.data(), values.size() * sizeof(double));
  in.remove_prefix(values.size() * sizeof(double));
  const auto zeros = Take(in, QuantileSketch::kMaxCount, "a sketch's zero count");
  const auto bins = Take(in, kBinRange + 1, "a sketch's bin count");
  if (bins == 0) {
    return QuantileSketch::FromParts(std::move(values), static_cast<std::int64_t>(zeros),
                                     std::vector<Bin>{});
  }
  // A bin takes a byte of kGapsAndCounts, two bits of kBitRuns at the least.
  if (bins > 4 * in.size()) Fail("it ends inside a sketch's bins");
  const std::int64_t first =
      QuantileSketch::kMinBinIndex +
      static_cast<std::int64_t>(Take(in, kBinRange, "a sketch's lowest bin"));
  if (in.empty()) Fail("it ends inside a sketch's layout");
  const auto layout = static_cast<std::uint8_t>(in.front());
  in.remove_prefix(1);
  if (layout == static_cast<std::uint8_t>(SketchLayout::kGapsAndCounts)) {
    return QuantileSketch::FromParts(
        std::move(values), static_cast<std::int64_t>(zeros),
        TakeGapsAndCounts(in, static_cast<std::size_t>(bins), first));
  }
  if (layout == static_cast<std::uint8_t>(SketchLayout::kBitRuns)) {
    return QuantileSketch::FromBitRuns(std::move(values),
                                       static_cast<std::int64_t>(zeros),
                                       BitRuns::Take(in, bins, first));
  }
  Fail("a sketch's bin layout " + std::to_string(layout) + " is unknown");
}

}  // namespace mpcal::experiments
