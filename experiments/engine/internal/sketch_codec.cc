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

// Reads runs of one-bits, least significant first, 64 bits at a time.
class BitReader {
 public:
  static constexpr std::uint64_t kEnded = ~std::uint64_t{0};
  explicit BitReader(std::string_view bytes)
      : begin_(bytes.data()), next_(begin_), end_(begin_ + bytes.size()) {}

  // The length of the run of one-bits from here, passing the zero-bit that ends
  // it; kEnded if the bytes end first.
  std::uint64_t TakeRun() {
    if (held_ < 57) Refill();
    const int run = std::countr_one(buffer_);
    if (run >= held_) return TakeLongRun();
    buffer_ = (buffer_ >> run) >> 1;  // run + 1 may be 64
    held_ -= run + 1;
    return static_cast<std::uint64_t>(run);
  }
  // The bytes the runs took, up to the end of the last one's byte.
  std::size_t BytesTaken() const {
    return static_cast<std::size_t>(next_ - begin_) - static_cast<std::size_t>(held_ / 8);
  }
  // Whether the rest of the last run's byte is zero-bits.
  bool PaddingIsZero() const { return (buffer_ & ((1u << (held_ % 8)) - 1)) == 0; }

 private:
  // Fills the buffer to 57 bits or more while there are bytes. Eight bytes at once
  // may put bits beyond held_ too: the stream's own, put again at the next refill.
  void Refill() {
    if (end_ - next_ >= 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, next_, sizeof word);
      buffer_ |= word << held_;
      const int bytes = (63 - held_) / 8;
      next_ += bytes;
      held_ += 8 * bytes;
      return;
    }
    for (; held_ <= 56 && next_ < end_; held_ += 8) {
      buffer_ |= std::uint64_t{static_cast<unsigned char>(*next_++)} << held_;
    }
  }
  // A run reaching past the bits held: every bit held is a one.
  std::uint64_t TakeLongRun() {
    std::uint64_t ones = 0;
    for (;;) {
      const int run = std::countr_one(buffer_);
      if (run < held_) {
        buffer_ = (buffer_ >> run) >> 1;
        held_ -= run + 1;
        return ones + static_cast<std::uint64_t>(run);
      }
      ones += static_cast<std::uint64_t>(held_);
      buffer_ = 0;
      held_ = 0;
      Refill();
      if (held_ == 0) return kEnded;
    }
  }
  const char* begin_;
  const char* next_;
  const char* end_;
  std::uint64_t buffer_ = 0;
  int held_ = 0;  // the bits of buffer_ not yet taken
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

std::vector<Bin> TakeBitRuns(std::string_view& in, std::size_t bins, std::int64_t first) {
  const auto span =
      Take(in, static_cast<std::uint64_t>(QuantileSketch::kMaxBinIndex - first),
           "a sketch's span");
  const std::size_t map_bytes = span / 8 + 1;
  if (in.size() < map_bytes) Fail("it ends inside a sketch's bins");
  std::vector<Bin> out(bins);
  std::size_t k = 0;
  BitReader counts(in.substr(map_bytes));
  for (std::size_t at = 0; at < map_bytes; at += 8) {
    std::uint64_t word = 0;
    std::memcpy(&word, in.data() + at, std::min<std::size_t>(8, map_bytes - at));
    for (; word != 0; word &= word - 1, ++k) {
      if (k == bins) Fail("a sketch holds more bins than it says");
      const std::uint64_t ones = counts.TakeRun();
      if (ones == BitReader::kEnded) Fail("it ends inside a sketch's bin counts");
      out[k].index = static_cast<std::int32_t>(first + static_cast<std::int64_t>(8 * at) +
                                               std::countr_zero(word));
      out[k].count = static_cast<std::int64_t>(ones) + 1;
    }
  }
  if (k != bins) Fail("a sketch holds fewer bins than it says");
  // Bit 0 and bit s set, none beyond: one span for one set of bins.
  if (out.front().index != first ||
      out.back().index != first + static_cast<std::int64_t>(span)) {
    Fail("a sketch's span does not end at bins that hold values");
  }
  if (!counts.PaddingIsZero()) {
    Fail("a sketch's bin counts end in bits that are not zero");
  }
  in.remove_prefix(map_bytes + counts.BytesTaken());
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
  std::vector<Bin> parts;
  if (bins > 0) {
    // A bin takes a byte of kGapsAndCounts, two bits of kBitRuns at the least.
    if (bins > 4 * in.size()) Fail("it ends inside a sketch's bins");
    const std::int64_t first =
        QuantileSketch::kMinBinIndex +
        static_cast<std::int64_t>(Take(in, kBinRange, "a sketch's lowest bin"));
    if (in.empty()) Fail("it ends inside a sketch's layout");
    const auto layout = static_cast<std::uint8_t>(in.front());
    in.remove_prefix(1);
    if (layout == static_cast<std::uint8_t>(SketchLayout::kGapsAndCounts)) {
      parts = TakeGapsAndCounts(in, static_cast<std::size_t>(bins), first);
    } else if (layout == static_cast<std::uint8_t>(SketchLayout::kBitRuns)) {
      parts = TakeBitRuns(in, static_cast<std::size_t>(bins), first);
    } else {
      Fail("a sketch's bin layout " + std::to_string(layout) + " is unknown");
    }
  }
  return QuantileSketch::FromParts(std::move(values), static_cast<std::int64_t>(zeros),
                                   std::move(parts));
}

}  // namespace mpcal::experiments
