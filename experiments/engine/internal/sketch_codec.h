// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A quantile sketch as bytes in block format 4 (block_codec.h), and the LEB128
// integers that format writes: a block of 256 trials has ~180 bins in each of its 18
// sketches (of ~650 between its lowest and highest), whose 12 bytes each in format 3
// were over 90% of the block.
//
//   varint e, then e x f64     the exact values, ascending
//   varint z                   the exact zeros of a histogram
//   varint b                   the histogram's bins; when b > 0:
//     varint i_0 - kMinBinIndex  the lowest bin's index
//     u8 layout, the shorter of the two (kGapsAndCounts when they tie):
//       kGapsAndCounts  per bin k: varint i_k - i_(k-1) - 1 (k > 0), varint c_k - 1
//       kBitRuns        varint s = i_(b-1) - i_0; ceil((s + 1) / 8) bytes, bit j set
//                       when bin i_0 + j holds values; then per bin, in order, c_k - 1
//                       one-bits and a zero-bit, padded with zero-bits to a byte
//   (bits least significant first; a varint: 7 bits a byte, least significant
//   first, the high bit set on every byte but its last)
//
// kBitRuns takes s + sum c_k bits, ~115 bytes for such a sketch (kGapsAndCounts
// ~360); kGapsAndCounts bounds what few values far apart, or large counts, take.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "experiments/engine/quantile_sketch.h"

namespace mpcal::experiments {

inline void PutVarint(std::uint64_t value, std::string& out) {
  for (; value >= 0x80; value >>= 7) out.push_back(static_cast<char>(value | 0x80));
  out.push_back(static_cast<char>(value));
}

inline std::size_t VarintBytes(std::uint64_t value) {
  return static_cast<std::size_t>(std::bit_width(value | 1) + 6) / 7;
}

// Takes one varint from the front of `in`; false, leaving `in`, when `in` ends
// inside it or it does not fit 64 bits.
inline bool TakeVarint(std::string_view& in, std::uint64_t& value) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < in.size() && k < 10; ++k) {
    const auto byte = static_cast<std::uint8_t>(in[k]);
    if (k == 9 && byte > 1) return false;  // bit 64 and beyond
    v |= std::uint64_t{byte & 0x7Fu} << (7 * k);
    if (byte < 0x80) {
      value = v;
      in.remove_prefix(k + 1);
      return true;
    }
  }
  return false;
}

enum class SketchLayout : std::uint8_t { kGapsAndCounts = 0, kBitRuns = 1 };

void AppendSketch(const QuantileSketch& sketch, std::string& out);
// The sketch at the front of `in`, which it passes. Throws std::invalid_argument
// saying what is wrong: `in` ends inside it, a count beyond 2^53, a bin outside
// the sketch's range, an unknown layout, bits that disagree with the bin count,
// padding that is not zero, or parts QuantileSketch::FromParts refuses. A histogram
// of kBitRuns keeps its bins as those bits (bit_runs.h, QuantileSketch::FromBitRuns).
QuantileSketch TakeSketch(std::string_view& in);

}  // namespace mpcal::experiments
