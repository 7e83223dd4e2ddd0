// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Quantiles of the error magnitudes |e| of a study, mergeable so that the result is
// the same bits for any merge order or grouping.
//
// The engine reduces a block of trials into one sketch per statistic and merges the
// blocks; threads and processes split the blocks differently, so a sketch whose
// state depended on the merge order would make the report depend on the thread
// count. Here the state is canonical: it is a function of the multiset of values
// added, never of the order or grouping, so Merge is commutative and associative to
// the bit.
//
// Two regimes:
//   exact      count <= kExactCapacity: every value, sorted. Quantiles are the exact
//              order statistics.
//   histogram  as soon as the count would exceed kExactCapacity: the log-spaced bins
//              of DDSketch [Masson2019] with integer counts, plus a count of exact
//              zeros. Once a histogram, always a histogram.
// Both regimes are canonical (a sorted multiset; integer counts per bin, the bin of
// a value not depending on when it was binned, == and bins() seeing only the bins
// that hold values), and whether a sketch is exact depends only on its total count,
// which does not depend on the grouping either. A sketch may also be binned from the
// start (StartBinned): the engine's blocks of a run that will hold more than
// kExactCapacity values, so that the threads bin their own values and the merge in block
// order only adds counts. Such a run ends in the same histogram as one whose blocks were
// exact. (The bin of a value goes through log(), so the processes of one study are
// assumed to run one build, as for every other floating-point statistic; BinIndex gives
// the bins of log() without calling it for nearly every value, quantile_sketch.cc.)
//
// Why a value-relative sketch and not a rank-error one (GK, KLL): the report gives
// p99.9. A rank-error sketch returns a value whose rank is within eps*n of the
// asked one; p99.9 and p99.8 are 1e-3*n apart in rank, so telling them apart needs
// eps < 1e-4, i.e. a large sketch, and even then its value error in the thin tail
// is whatever the gap between order statistics there happens to be. Log-spaced bins keep
// the rank exact and round only the value, by at most alpha relative, so p99.9 is as
// accurate as the median, and the bins are few: ~230 per decade for alpha = 0.005.

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "experiments/engine/internal/bit_runs.h"

namespace mpcal::experiments {

class QuantileSketch {
 public:
  // Runs of up to this many values are kept exactly.
  static constexpr std::int64_t kExactCapacity = 1024;
  // alpha: the relative accuracy of a quantile in the histogram regime.
  static constexpr double kRelativeAccuracy = 0.005;
  // gamma = (1 + alpha) / (1 - alpha): the ratio of a bin's upper to lower edge.
  static constexpr double kGamma = (1.0 + kRelativeAccuracy) / (1.0 - kRelativeAccuracy);
  // Total counts up to 2^53, so that a count converts to double exactly; beyond it
  // Add and Merge throw std::overflow_error.
  static constexpr std::int64_t kMaxCount = std::int64_t{1} << 53;

  // One histogram bin: `count` values v with gamma^(index-1) < v <= gamma^index.
  struct Bin {
    std::int32_t index = 0;
    std::int64_t count = 0;
    bool operator==(const Bin&) const = default;
  };

  // Adds one magnitude; it must be finite and >= 0 (std::invalid_argument naming
  // the value otherwise). -0 is stored as +0.
  void Add(double magnitude);
  // Adds every value of `other` (which may be *this). The result does not depend on
  // the order or grouping of merges: a.Merge(b) == b.Merge(a), and
  // (a+b)+c == a+(b+c), with ==.
  void Merge(const QuantileSketch& other);

  std::int64_t count() const;
  bool empty() const { return count() == 0; }
  // True in the exact regime (count <= kExactCapacity, never converted or binned).
  bool exact() const { return !binned_; }
  // Makes an empty sketch a histogram from its first value on (std::logic_error if
  // it holds any).
  void StartBinned();

  // The nearest-rank quantile q = numerator / denominator, 0 <= q <= 1: the k-th
  // smallest value x_(k) with
  //
  //   k = max(1, ceil(numerator * count / denominator)),
  //
  // computed in integers, so p99.9 is Quantile(999, 1000) with no rounding of q.
  // Exact regime: x_(k) itself. Histogram regime: the representative v of the bin
  // holding x_(k) (0 if x_(k) is an exact zero), with
  //
  //   |v - x_(k)| <= alpha * x_(k),   alpha = kRelativeAccuracy,
  //
  // for normal x_(k) >= DBL_MIN (a subnormal magnitude has too few significant
  // bits for a relative bound), up to the rounding of log(x_(k)) and exp(): ~4 |ln
  // x_(k)| ulps relative, i.e. ~1e-15 near 1 and ~1e-13 at the ends of the range.
  // nullopt when empty. Throws std::invalid_argument if not
  // 0 <= numerator <= denominator with denominator >= 1, and if, with the fraction
  // reduced, numerator * (count mod denominator) overflows int64 (possible only for
  // denominators beyond ~3e9).
  std::optional<double> Quantile(std::int64_t numerator, std::int64_t denominator) const;

  // The bin of a finite magnitude v > 0 (std::invalid_argument otherwise):
  //
  //   i = ceil(log(v) / log(gamma)),   gamma^(i-1) < v <= gamma^i.
  //
  // Every finite positive double gives kMinBinIndex <= i <= kMaxBinIndex.
  static std::int32_t BinIndex(double magnitude);
  // log(denorm_min) / log(gamma) = -74443.4 and log(DBL_MAX) / log(gamma) = 70977.7,
  // far from an integer, so these do not depend on the last bit of log().
  static constexpr std::int32_t kMinBinIndex = -74443;  // BinIndex(denorm_min)
  static constexpr std::int32_t kMaxBinIndex = 70978;   // BinIndex(DBL_MAX)
  // The value a bin reports: r = 2 gamma^i / (gamma + 1) = (1 - alpha) gamma^i,
  // within alpha relative of both edges and so of every value in the bin; clamped
  // to DBL_MAX for the top bin (still within alpha of its values, all <= DBL_MAX).
  // index must be in [kMinBinIndex, kMaxBinIndex] (std::invalid_argument).
  static double BinRepresentative(std::int32_t index);

  // The state, for codecs. Exact regime: exact_values() sorted ascending, the rest
  // empty. Histogram regime: exact_values() empty, bins() strictly ascending by
  // index with counts >= 1 (of a dense histogram built from its counts at each
  // call, into a member: not for two threads reading one sketch at once, which the
  // engine never does).
  const std::vector<double>& exact_values() const { return exact_values_; }
  std::int64_t zero_count() const { return zero_count_; }
  const std::vector<Bin>& bins() const;

  // Rebuilds a sketch from its parts as read from outside, checking that they are
  // one of the two forms above (the histogram's indexes in [kMinBinIndex,
  // kMaxBinIndex], its total <= kMaxCount; a histogram of few values is a block's
  // binned from the start; no zeros and no bins is the exact form);
  // std::invalid_argument saying what is wrong otherwise.
  // FromParts(x.exact_values(), x.zero_count(), x.bins()) == x. A histogram keeps
  // `bins` as they are (sparse) until values are added or merged into it: merged
  // into another, as rank 0 merges a block it received, it costs its bins, not the
  // span between its lowest and highest.
  static QuantileSketch FromParts(std::vector<double> exact_values,
                                  std::int64_t zero_count, std::vector<Bin> bins);
  // The same, of bins as block format 4's bit runs hold them (internal/bit_runs.h,
  // checked as they were read), kept as those bits until values are added or merged
  // into it. Merged into another, it costs its bins, with no list of them made.
  static QuantileSketch FromBitRuns(std::vector<double> exact_values,
                                    std::int64_t zero_count, BitRuns bins);

  // Same multiset (exact) or same counts (histogram).
  bool operator==(const QuantileSketch& other) const;

 private:
  void AddExactOrLast(double magnitude);
  void ConvertToHistogram();
  void AddToHistogram(double magnitude);

  std::vector<double> exact_values_;  // exact regime only, sorted ascending
  std::int64_t zero_count_ = 0;       // histogram regime only
  // The histogram as dense counts of bins first_index_ .. first_index_ + size - 1:
  // every bin holding a value, and room around them (Span), so that a block's values
  // and the merges in block order only add counts nearly always. bins() gives it
  // sparse, in bins_; Occupied(): the offsets [begin, end) from the lowest to the
  // highest bin holding a value. Or, from FromParts, sparse_bins_ or bit_runs_ and no
  // counts_ until Densify (at the first value added or merged into it).
  bool sparse() const { return !sparse_bins_.empty() || !bit_runs_.empty(); }
  void Span(std::int32_t lo, std::int32_t hi);
  void CountBin(std::int32_t index, std::int64_t n);
  void Densify();
  void MergeBins(const QuantileSketch& other);
  std::pair<std::size_t, std::size_t> Occupied() const;
  static constexpr std::int32_t kMinRoom = 128;  // bins, ~0.55 of a decade
  std::int32_t first_index_ = 0;
  std::vector<std::int64_t> counts_;
  std::vector<Bin> sparse_bins_;      // FromParts's histogram, until Densify
  BitRuns bit_runs_;                  // or the one of bit runs
  mutable std::vector<Bin> bins_;     // bins()'s answer, rebuilt at each call
  std::int64_t histogram_count_ = 0;  // zero_count_ + sum of counts_
  bool binned_ = false;               // the histogram regime
};

}  // namespace mpcal::experiments
