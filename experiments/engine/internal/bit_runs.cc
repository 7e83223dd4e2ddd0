// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/internal/bit_runs.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <stdexcept>
#include <string>

#include "experiments/engine/internal/sketch_codec.h"
#include "experiments/engine/quantile_sketch.h"

namespace mpcal::experiments {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

// The 64 bits of `bytes` from byte `at` on, zero beyond their end.
std::uint64_t WordAt(std::string_view bytes, std::size_t at) {
  std::uint64_t word = 0;
  std::memcpy(&word, bytes.data() + at, std::min<std::size_t>(8, bytes.size() - at));
  return word;
}

// The set bits of `word`. (std::popcount is a library call on the build's baseline
// x86-64, which has no popcnt instruction.)
int Ones(std::uint64_t word) {
  word -= (word >> 1) & 0x5555555555555555u;
  word = (word & 0x3333333333333333u) + ((word >> 2) & 0x3333333333333333u);
  word = (word + (word >> 4)) & 0x0F0F0F0F0F0F0F0Fu;
  return static_cast<int>((word * 0x0101010101010101u) >> 56);
}

// The bit position of the k-th (k >= 1) zero-bit of `word`, which has k or more: the
// byte that holds it, then the bit.
int KthZero(std::uint64_t word, std::uint64_t k) {
  std::uint64_t zeros = ~word;
  int at = 0;
  for (int here = Ones(zeros & 0xFF); static_cast<std::uint64_t>(here) < k;
       here = Ones(zeros & 0xFF)) {
    k -= static_cast<std::uint64_t>(here);
    zeros >>= 8;
    at += 8;
  }
  for (; k > 1; --k) zeros &= zeros - 1;
  return at + std::countr_zero(zeros);
}

// The bits the counts of `bins` bins take at the front of `counts`: up to and with
// its bins-th zero-bit; 0 when `counts` ends first.
std::uint64_t CountBits(std::string_view counts, std::uint64_t bins) {
  std::uint64_t zeros = 0;
  for (std::size_t at = 0; at < counts.size(); at += 8) {
    const std::size_t bits = 8 * std::min<std::size_t>(8, counts.size() - at);
    const std::uint64_t word = WordAt(counts, at);
    const std::uint64_t real =
        bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
    const auto here = static_cast<std::uint64_t>(Ones(~word & real));
    if (zeros + here >= bins) {
      return 8 * at + static_cast<std::uint64_t>(KthZero(word, bins - zeros)) + 1;
    }
    zeros += here;
  }
  return 0;
}

// Checks that the bitmap `map` of a span `span` has `bins` bins, bits 0 and span its
// lowest and highest (one span for one set of bins).
void CheckBitmap(std::string_view map, std::uint64_t bins, std::uint64_t span) {
  std::uint64_t set = 0, word = 0;
  for (std::size_t at = 0; at < map.size(); at += 8) {
    word = WordAt(map, at);
    set += static_cast<std::uint64_t>(Ones(word));
  }
  if (set > bins) Fail("a sketch holds more bins than it says");
  if (set < bins) Fail("a sketch holds fewer bins than it says");
  // The last word is bit s's (the bitmap's bytes are s / 8 + 1).
  if ((map.front() & 1) == 0 || std::bit_width(word) != span % 64 + 1) {
    Fail("a sketch's span does not end at bins that hold values");
  }
}

// The one-bits of the counts, in order, run by run, each run as the bin whose count
// it is part of.
class OneBits {
 public:
  OneBits(const std::uint64_t* words, std::size_t n) : words_(words), n_(n) {}
  // Calls f(k, n) for each run of n one-bits of a bin k < end (a bin's run across
  // words in pieces), from where the last call stopped.
  template <class F>
  void Before(std::size_t end, F f) {
    for (;;) {
      while (word_ == 0) {
        if (at_ == n_) return;
        base_ = 64 * at_;
        word_ = words_[at_++];
      }
      // A one-bit at bit p after u one-bits: part of bin p - u, as the ones up to the
      // next zero-bit.
      const int from = std::countr_zero(word_);
      const std::uint64_t k = base_ + static_cast<std::uint64_t>(from) - ones_;
      if (k >= end) return;
      const int run = std::countr_one(word_ >> from);
      f(static_cast<std::size_t>(k), static_cast<std::int64_t>(run));
      word_ &= word_ + (word_ & (0 - word_));  // the lowest run cleared
      ones_ += static_cast<std::uint64_t>(run);
    }
  }

 private:
  const std::uint64_t* words_;
  std::size_t n_;
  std::size_t at_ = 0;      // the next word to read
  std::uint64_t word_ = 0;  // the one-bits of the last word read not yet passed
  std::uint64_t base_ = 0;  // its first bit
  std::uint64_t ones_ = 0;  // the one-bits passed
};

// The bitmap is walked in chunks of this many words: a chunk's bins first, kStep bits
// a step (a loop of one bit a step ends at an unforeseeable bit of every word, and
// costs a mispredicted branch a bin more often; 2 measured fastest), their offsets
// kept, then the one-bits of their counts. A block's sketch (a span of ~650) is one
// chunk.
constexpr std::size_t kChunkWords = 16;
constexpr std::size_t kStep = 2;

}  // namespace

template <class OnBin, class OnOne>
void BitRuns::Walk(OnBin on_bin, OnOne on_one) const {
  OneBits ones(words_.data() + map_words_, words_.size() - map_words_);
  // The chunk's bins' offsets, and room for the steps past a word's last bin.
  std::array<std::uint32_t, 64 * kChunkWords + kStep> at;
  std::size_t k = 0;  // bins so far
  for (std::size_t chunk = 0; chunk < map_words_; chunk += kChunkWords) {
    std::size_t n = 0;
    const std::size_t end = std::min(map_words_, chunk + kChunkWords);
    for (std::size_t w = chunk; w < end; ++w) {
      const auto base = static_cast<std::uint32_t>(64 * w);
      for (std::uint64_t word = words_[w]; word != 0;) {
        for (std::size_t step = 0; step < kStep; ++step) {
          // Past the word's last bin: the word's first offset (countr_zero(0) is
          // 64), not a bin.
          const bool bin = word != 0;
          at[n] = base + static_cast<std::uint32_t>(std::countr_zero(word) & 63);
          on_bin(at[n], k + n, bin);
          n += bin ? 1 : 0;
          word &= word - 1;
        }
      }
    }
    ones.Before(
        k + n, [&](std::size_t bin, std::int64_t run) { on_one(at[bin - k], bin, run); });
    k += n;
  }
}

void BitRuns::AddTo(std::int64_t* counts) const {
  Walk([counts](std::size_t offset, std::size_t,
                bool bin) { counts[offset] += bin ? 1 : 0; },
       [counts](std::size_t offset, std::size_t, std::int64_t run) {
         counts[offset] += run;
       });
}

template <class Bin>
void BitRuns::AppendTo(std::vector<Bin>& bins) const {
  const std::size_t start = bins.size();
  Walk(
      [&](std::size_t offset, std::size_t, bool bin) {
        if (bin) bins.push_back({first_ + static_cast<std::int32_t>(offset), 1});
      },
      [&](std::size_t, std::size_t k, std::int64_t run) {
        bins[start + k].count += run;
      });
}

template void BitRuns::AppendTo(std::vector<QuantileSketch::Bin>&) const;

BitRuns BitRuns::Take(std::string_view& in, std::uint64_t bins, std::int64_t first) {
  std::uint64_t span = 0;
  if (!TakeVarint(in, span)) Fail("it ends inside a sketch's span");
  if (span > static_cast<std::uint64_t>(QuantileSketch::kMaxBinIndex - first)) {
    Fail("a sketch's span out of range");
  }
  const std::size_t map_bytes = span / 8 + 1;
  if (in.size() < map_bytes) Fail("it ends inside a sketch's bins");
  CheckBitmap(in.substr(0, map_bytes), bins, span);
  const std::string_view counts = in.substr(map_bytes);
  const std::uint64_t bits = CountBits(counts, bins);
  if (bits == 0) Fail("it ends inside a sketch's bin counts");
  const std::size_t count_bytes = (bits + 7) / 8;
  const auto last_byte = static_cast<unsigned char>(counts[count_bytes - 1]);
  if ((last_byte >> (bits - 8 * (count_bytes - 1))) != 0) {
    Fail("a sketch's bin counts end in bits that are not zero");
  }
  BitRuns runs;
  runs.first_ = static_cast<std::int32_t>(first);
  runs.span_ = static_cast<std::int32_t>(span);
  runs.total_ = static_cast<std::int64_t>(bits);
  runs.map_words_ = (map_bytes + 7) / 8;
  runs.words_.assign(runs.map_words_ + (count_bytes + 7) / 8, 0);
  std::memcpy(runs.words_.data(), in.data(), map_bytes);
  std::memcpy(runs.words_.data() + runs.map_words_, counts.data(), count_bytes);
  in.remove_prefix(map_bytes + count_bytes);
  return runs;
}

}  // namespace mpcal::experiments
