// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The bin index of the quantile sketch computed without log() (quantile_sketch.cc).

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace mpcal::experiments {

// The bin of QuantileSketch::BinIndex, ceil(log(v) / log(gamma)), without log() and its
// division for nearly every value. With v = 2^e m, m in [1, 2), and c the centre of m's
// 1/128 of an octave,
//
//   x = ln v / ln gamma = e (ln 2 / ln gamma) + ln c / ln gamma + ln(1 + r) / ln gamma,
//   r = m / c - 1,   |r| <= 1/257,
//
// ln(1 + r) by its series to r^3 (the rest below r^4 / 4 < 6e-11, 6e-9 in x), the two
// constants and the table of ln c / ln gamma rounded once each (~1e-11 in x at
// |x| <= 74444). x is then within ~1e-8 of the real ratio, and the exact
// definition within ~3e-11 of it (log() within an ulp of ln v <= 745, the rounded
// ln gamma and the division), so both have the same ceiling unless x is within
// kNearInteger of an integer; there, and for subnormal v, the exact definition
// decides. The bins are therefore exactly BinIndex's, at a fraction of its cost.
class FastBinIndex {
 public:
  // log_gamma: the value of log(gamma) the definition divides by.
  explicit FastBinIndex(double log_gamma)
      : log_gamma_(log_gamma),
        inverse_log_gamma_(1.0 / log_gamma),
        octave_in_bins_(0.69314718055994530942 / log_gamma) {  // ln 2 / ln gamma
    for (int j = 0; j < kCells; ++j) {
      const double c = 1.0 + (j + 0.5) / kCells;
      inverse_centre_[j] = 1.0 / c;
      log_centre_in_bins_[j] = std::log(c) / log_gamma;
    }
  }

  std::int32_t operator()(double v) const {  // v finite and > 0
    if (v < std::numeric_limits<double>::min()) return Exact(v);
    const auto bits = std::bit_cast<std::uint64_t>(v);
    const auto exponent = static_cast<int>(bits >> 52) - 1023;
    const auto cell = static_cast<std::size_t>((bits >> (52 - kCellBits)) & (kCells - 1));
    const double m = std::bit_cast<double>((bits & kMantissa) | kOne);
    const double r = m * inverse_centre_[cell] - 1.0;
    const double series = r + (r * r) * (-0.5 + r * (1.0 / 3.0));  // ln(1 + r)
    const double x = exponent * octave_in_bins_ + log_centre_in_bins_[cell] +
                     series * inverse_log_gamma_;
    // n = x rounded to the nearest integer (|x| < 2^51: adding 1.5 2^52 rounds its
    // fraction away), d = x - n in [-1/2, 1/2], both exact.
    const double shifted = x + kRoundingShift;
    const double n = shifted - kRoundingShift;
    const double d = x - n;
    if (std::abs(d) < kNearInteger) return Exact(v);
    return static_cast<std::int32_t>(n) + (d > 0.0 ? 1 : 0);
  }

 private:
  // The definition itself.
  std::int32_t Exact(double v) const {
    return static_cast<std::int32_t>(std::ceil(std::log(v) / log_gamma_));
  }
  static constexpr int kCellBits = 7;
  static constexpr int kCells = 1 << kCellBits;
  static constexpr std::uint64_t kMantissa = (std::uint64_t{1} << 52) - 1;
  static constexpr std::uint64_t kOne = std::uint64_t{1023} << 52;  // 1.0's exponent
  static constexpr double kRoundingShift = 6755399441055744.0;      // 1.5 2^52
  // Far above the ~1e-8 the two computations can differ by: a value falls back
  // with probability 2e-6.
  static constexpr double kNearInteger = 1e-6;
  double log_gamma_;
  double inverse_log_gamma_;
  double octave_in_bins_;
  std::array<double, kCells> inverse_centre_;
  std::array<double, kCells> log_centre_in_bins_;
};

}  // namespace mpcal::experiments
