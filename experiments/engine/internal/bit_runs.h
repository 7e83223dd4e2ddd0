// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A histogram's bins as block format 4's kBitRuns layout holds them
// (sketch_codec.h): read and checked once, then kept as those bits, so that a block
// rank 0 receives (a shard's block, a batch of one) costs the check and copy of ~120
// bytes a sketch to decode and its bins to merge, with no list of bins in between
// (which took ~80% of the block's 14 us: the bins decoded one by one, checked again
// as a list, then merged).
//
//   bitmap   bit j set when bin first + j holds values, j = 0 .. span
//   counts   per bin, in order, c_k - 1 one-bits and a zero-bit
//
// Bin k's count is 1 + the one-bits before the k-th zero-bit: a one-bit at bit p of
// the counts, after u one-bits, belongs to bin p - u. Both streams are kept in
// 64-bit words, zero beyond their last bit.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace mpcal::experiments {

class BitRuns {
 public:
  BitRuns() = default;  // no bins
  // Takes the layout's bytes after its layout byte from the front of `in` (the span,
  // the bitmap, the counts), of a sketch that said it has `bins` >= 1 bins from bin
  // `first` on, and passes them. Throws std::invalid_argument saying what is wrong:
  // `in` ends inside them, a span past kMaxBinIndex, a bitmap of other than `bins`
  // bins or whose bits 0 and span are not its lowest and highest, counts with
  // padding that is not zero.
  static BitRuns Take(std::string_view& in, std::uint64_t bins, std::int64_t first);

  bool empty() const { return words_.empty(); }
  std::int32_t first() const { return first_; }
  std::int32_t last() const { return first_ + span_; }
  // The sum of the counts (one bit each).
  std::int64_t total() const { return total_; }

  // counts[i - first()] += bin i's count, for every bin i.
  void AddTo(std::int64_t* counts) const;
  // Appends every bin, ascending, to `bins` (of QuantileSketch::Bin: index, count).
  template <class Bin>
  void AppendTo(std::vector<Bin>& bins) const;

 private:
  // on_bin(i - first(), k, true) for each bin i, the k-th, ascending (and between
  // them on_bin(an offset, k, false), no bin), and on_one(i - first(), k, n) for
  // each run of n one-bits of its count (bit_runs.cc).
  template <class OnBin, class OnOne>
  void Walk(OnBin on_bin, OnOne on_one) const;

  std::int32_t first_ = 0;
  std::int32_t span_ = 0;
  std::int64_t total_ = 0;
  std::size_t map_words_ = 0;
  std::vector<std::uint64_t> words_;  // the bitmap's words, then the counts'
};

}  // namespace mpcal::experiments
