// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/quantile_sketch.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "experiments/engine/internal/fast_bin_index.h"

namespace mpcal::experiments {
namespace {

using Bin = QuantileSketch::Bin;

// Every digit, so a message names the exact value (1e-9 and 1e-10 differ).
std::string Str(double x) {
  std::ostringstream out;
  out.precision(std::numeric_limits<double>::max_digits10);
  out << x;
  return out.str();
}

double LogGamma() {
  static const double log_gamma = std::log(QuantileSketch::kGamma);
  return log_gamma;
}

const FastBinIndex kFastBinIndex(LogGamma());

// log(2 / (gamma + 1)) = log(1 - alpha): the representative's offset below the
// bin's upper edge, in the log domain.
double LogRepresentativeOffset() {
  static const double offset = std::log1p(-QuantileSketch::kRelativeAccuracy);
  return offset;
}

// k = max(1, ceil(num * n / den)) in integers, 0 <= num <= den, 1 <= den, 0 <= n.
// The fraction is first reduced (999/1000 stays, 2^62/2^62 becomes 1/1). With
// n = q * den + r (0 <= r < den): num * n / den = num * q + num * r / den, where
// num * q <= n cannot overflow and only num * r (< den^2) can.
std::int64_t NearestRank(std::int64_t num, std::int64_t den, std::int64_t n) {
  const std::int64_t g = std::gcd(num, den);  // >= 1 as den >= 1
  num /= g;
  den /= g;
  const std::int64_t q = n / den, r = n % den;
  if (r > 0 && num > std::numeric_limits<std::int64_t>::max() / r) {
    throw std::invalid_argument(
        "QuantileSketch::Quantile: numerator = " + std::to_string(num) +
        " times count mod denominator = " + std::to_string(r) + " overflows int64");
  }
  const std::int64_t k = num * q + (num * r) / den + ((num * r) % den != 0 ? 1 : 0);
  return std::max<std::int64_t>(1, k);
}

void CheckExactForm(const std::vector<double>& values) {
  const std::string where = "QuantileSketch::FromParts: ";
  if (static_cast<std::int64_t>(values.size()) > QuantileSketch::kExactCapacity) {
    throw std::invalid_argument(where + std::to_string(values.size()) +
                                " exact values, more than the capacity " +
                                std::to_string(QuantileSketch::kExactCapacity));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    // signbit also rejects -0, which Add never stores.
    if (!std::isfinite(values[i]) || std::signbit(values[i])) {
      throw std::invalid_argument(where + "exact_values[" + std::to_string(i) + "] = " +
                                  Str(values[i]) + " (must be finite and >= +0)");
    }
    if (i > 0 && values[i] < values[i - 1]) {
      throw std::invalid_argument(where + "exact_values[" + std::to_string(i) +
                                  "] = " + Str(values[i]) + " is below exact_values[" +
                                  std::to_string(i - 1) + "] = " + Str(values[i - 1]) +
                                  " (must be sorted ascending)");
    }
  }
}

// Throws saying what is wrong with bins[i], which CheckHistogramForm found wrong.
void CheckBin(const std::vector<Bin>& bins, std::size_t i) {
  const auto where = [i] {
    return "QuantileSketch::FromParts: bins[" + std::to_string(i) + "]";
  };
  const Bin& b = bins[i];
  if (b.index < QuantileSketch::kMinBinIndex || b.index > QuantileSketch::kMaxBinIndex) {
    throw std::invalid_argument(where() + ".index = " + std::to_string(b.index) +
                                " is outside [" +
                                std::to_string(QuantileSketch::kMinBinIndex) + ", " +
                                std::to_string(QuantileSketch::kMaxBinIndex) + "]");
  }
  if (i > 0 && b.index <= bins[i - 1].index) {
    throw std::invalid_argument(where() + ".index = " + std::to_string(b.index) +
                                " is not above bins[" + std::to_string(i - 1) +
                                "].index = " + std::to_string(bins[i - 1].index) +
                                " (must be strictly ascending)");
  }
  if (b.count < 1) {
    throw std::invalid_argument(where() + ".count = " + std::to_string(b.count) +
                                " (must be >= 1)");
  }
}

// The total count of a histogram read from outside, after checking it.
// One test of each bin, with no message built unless one fails: rank 0 checks
// every bin of every block it receives.
std::int64_t CheckHistogramForm(std::int64_t zero_count, const std::vector<Bin>& bins) {
  const std::string where = "QuantileSketch::FromParts: ";
  std::int64_t total = zero_count;  // <= kMaxCount throughout: no overflow below
  if (total > QuantileSketch::kMaxCount) {
    throw std::invalid_argument(where + "zero_count = " + std::to_string(zero_count) +
                                " exceeds 2^53");
  }
  std::int32_t previous = QuantileSketch::kMinBinIndex - 1;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const Bin& b = bins[i];
    if (b.index <= previous || b.index > QuantileSketch::kMaxBinIndex || b.count < 1) {
      CheckBin(bins, i);
    }
    if (b.count > QuantileSketch::kMaxCount - total) {
      throw std::invalid_argument(where + "the total count exceeds 2^53 at bins[" +
                                  std::to_string(i) + "]");
    }
    total += b.count;
    previous = b.index;
  }
  return total;
}

void CheckZeroCount(std::int64_t zero_count) {
  if (zero_count < 0) {
    throw std::invalid_argument("QuantileSketch::FromParts: zero_count = " +
                                std::to_string(zero_count) + " (must be >= 0)");
  }
}

void CheckNoExactValues(const std::vector<double>& exact_values) {
  if (!exact_values.empty()) {
    throw std::invalid_argument(
        "QuantileSketch::FromParts: " + std::to_string(exact_values.size()) +
        " exact values and a histogram at once (a sketch is "
        "one or the other)");
  }
}

[[noreturn]] void RejectMagnitude(double magnitude) {
  throw std::invalid_argument("QuantileSketch::Add: magnitude = " + Str(magnitude) +
                              " (must be finite and >= 0)");
}

void CheckCount(std::int64_t total) {
  if (total > QuantileSketch::kMaxCount) {
    throw std::overflow_error("QuantileSketch: the count " + std::to_string(total) +
                              " would exceed 2^53");
  }
}

}  // namespace

void QuantileSketch::Add(double magnitude) {
  // One test for NaN, the infinities and the negatives (-0 passes).
  if (!(magnitude >= 0.0 && magnitude <= std::numeric_limits<double>::max())) {
    RejectMagnitude(magnitude);
  }
  if (binned_ && histogram_count_ < kMaxCount) {  // the engine's blocks
    AddToHistogram(magnitude);
    return;
  }
  AddExactOrLast(magnitude);
}

// The exact regime, its conversion, and a histogram at kMaxCount: out of Add's way.
void QuantileSketch::AddExactOrLast(double magnitude) {
  if (magnitude == 0.0) magnitude = 0.0;  // -0 -> +0: one bit pattern per value
  CheckCount(count() + 1);
  if (!binned_ && count() < kExactCapacity) {
    // Once per block: its trial loop then never reallocates.
    if (exact_values_.capacity() == 0) exact_values_.reserve(kExactCapacity);
    exact_values_.insert(
        std::upper_bound(exact_values_.begin(), exact_values_.end(), magnitude),
        magnitude);
    return;
  }
  if (!binned_) ConvertToHistogram();
  AddToHistogram(magnitude);
}

void QuantileSketch::StartBinned() {
  if (!empty()) {
    throw std::logic_error("QuantileSketch::StartBinned: the sketch holds values");
  }
  binned_ = true;
}

bool QuantileSketch::operator==(const QuantileSketch& other) const {
  // The same bins holding values are equal histograms, dense or sparse, whatever
  // room either span has around them.
  return binned_ == other.binned_ && histogram_count_ == other.histogram_count_ &&
         zero_count_ == other.zero_count_ && exact_values_ == other.exact_values_ &&
         bins() == other.bins();
}

const std::vector<QuantileSketch::Bin>& QuantileSketch::bins() const {
  if (!sparse_bins_.empty()) return sparse_bins_;
  bins_.clear();
  if (!bit_runs_.empty()) {
    bit_runs_.AppendTo(bins_);
    return bins_;
  }
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    if (counts_[k] > 0)
      bins_.push_back({first_index_ + static_cast<std::int32_t>(k), counts_[k]});
  }
  return bins_;
}

std::pair<std::size_t, std::size_t> QuantileSketch::Occupied() const {
  const auto nonzero = [](std::int64_t n) { return n != 0; };
  const auto first = std::find_if(counts_.begin(), counts_.end(), nonzero);
  if (first == counts_.end()) return {0, 0};
  const auto last = std::find_if(counts_.rbegin(), counts_.rend(), nonzero);
  return {static_cast<std::size_t>(first - counts_.begin()),
          static_cast<std::size_t>(counts_.rend() - last)};
}

// The room on each side of a histogram's first bin: ~2.2 decades, about what a
// block's 256 values of |N(0, s)| reach on either side of the first (~3 decades in
// all, most of them below it), so that a block's span is set once, not widened
// three or four times over.
constexpr std::int32_t kFirstRoom = 512;

// Widens the dense span to hold bins lo..hi, with room beyond them on each side it
// widens: kFirstRoom bins for the first span, then kMinRoom bins or half the span,
// within the range of bins. A block's values
// then move the span a few times rather than at each new extreme (a new lowest value
// moved every count), and the merges in block order rarely.
void QuantileSketch::Span(std::int32_t lo, std::int32_t hi) {
  const auto size = static_cast<std::int32_t>(counts_.size());
  const std::int32_t last = first_index_ + size - 1;
  if (size > 0 && lo >= first_index_ && hi <= last) return;
  const std::int32_t room = size == 0 ? kFirstRoom : std::max(kMinRoom, size / 2);
  const std::int32_t new_first =
      size > 0 && lo >= first_index_ ? first_index_ : std::max(kMinBinIndex, lo - room);
  const std::int32_t new_last =
      size > 0 && hi <= last ? last : std::min(kMaxBinIndex, hi + room);
  std::vector<std::int64_t> widened(static_cast<std::size_t>(new_last - new_first) + 1,
                                    0);
  if (size > 0)
    std::copy(counts_.begin(), counts_.end(),
              widened.begin() + (first_index_ - new_first));
  counts_ = std::move(widened);
  first_index_ = new_first;
}

// Out of line: AddToHistogram's rare path.
[[gnu::noinline]] void QuantileSketch::CountBin(std::int32_t index, std::int64_t n) {
  if (sparse()) Densify();
  Span(index, index);
  counts_[static_cast<std::size_t>(index - first_index_)] += n;
}

void QuantileSketch::Merge(const QuantileSketch& other) {
  if (&other == this) {
    const QuantileSketch copy = other;
    Merge(copy);
    return;
  }
  if (other.empty()) return;
  const std::int64_t total = count() + other.count();  // both <= 2^53: no overflow
  CheckCount(total);
  if (!binned_ && !other.binned_ && total <= kExactCapacity) {
    std::vector<double> merged;
    merged.reserve(kExactCapacity);
    std::merge(exact_values_.begin(), exact_values_.end(), other.exact_values_.begin(),
               other.exact_values_.end(), std::back_inserter(merged));
    exact_values_ = std::move(merged);
    return;
  }
  if (!binned_) ConvertToHistogram();
  if (sparse()) Densify();
  if (!other.binned_) {
    for (const double v : other.exact_values_) AddToHistogram(v);
  } else {
    zero_count_ += other.zero_count_;
    MergeBins(other);
  }
  histogram_count_ = total;
}

// Adds the bins of the histogram `other` to the dense counts: a sparse one bin by
// bin (a block rank 0 received), a dense one over its occupied span.
void QuantileSketch::MergeBins(const QuantileSketch& other) {
  if (!other.bit_runs_.empty()) {
    const BitRuns& runs = other.bit_runs_;
    Span(runs.first(), runs.last());
    runs.AddTo(&counts_[static_cast<std::size_t>(runs.first() - first_index_)]);
    return;
  }
  if (!other.sparse_bins_.empty()) {
    Span(other.sparse_bins_.front().index, other.sparse_bins_.back().index);
    for (const Bin& b : other.sparse_bins_) {
      counts_[static_cast<std::size_t>(b.index - first_index_)] += b.count;
    }
    return;
  }
  const auto [begin, end] = other.Occupied();
  if (begin == end) return;
  const std::int32_t lo = other.first_index_ + static_cast<std::int32_t>(begin);
  Span(lo, lo + static_cast<std::int32_t>(end - begin) - 1);
  const auto at = static_cast<std::size_t>(lo - first_index_);
  for (std::size_t k = begin; k < end; ++k) counts_[at + k - begin] += other.counts_[k];
}

// The sparse bins of FromParts into dense counts, for values to be added.
void QuantileSketch::Densify() {
  if (!bit_runs_.empty()) {
    const BitRuns runs = std::move(bit_runs_);
    bit_runs_ = {};
    Span(runs.first(), runs.last());
    runs.AddTo(&counts_[static_cast<std::size_t>(runs.first() - first_index_)]);
    return;
  }
  const std::vector<Bin> sparse = std::move(sparse_bins_);
  sparse_bins_ = {};
  Span(sparse.front().index, sparse.back().index);
  for (const Bin& b : sparse) {
    counts_[static_cast<std::size_t>(b.index - first_index_)] += b.count;
  }
}

std::int64_t QuantileSketch::count() const {
  return binned_ ? histogram_count_ : static_cast<std::int64_t>(exact_values_.size());
}

std::optional<double> QuantileSketch::Quantile(std::int64_t numerator,
                                               std::int64_t denominator) const {
  if (denominator < 1 || numerator < 0 || numerator > denominator) {
    throw std::invalid_argument(
        "QuantileSketch::Quantile: numerator / denominator = " +
        std::to_string(numerator) + " / " + std::to_string(denominator) +
        " (needs 0 <= numerator <= denominator, denominator >= 1)");
  }
  if (empty()) return std::nullopt;
  const std::int64_t k = NearestRank(numerator, denominator, count());
  if (exact()) return exact_values_[static_cast<std::size_t>(k - 1)];
  // The rank is exact: walk the zeros, then the bins ascending, to the one holding
  // the k-th value; only its value is rounded, to the bin's representative.
  std::int64_t cumulative = zero_count_;
  if (k <= cumulative) return 0.0;
  for (const Bin& b : sparse() ? bins() : sparse_bins_) {  // (empty when dense)
    cumulative += b.count;
    if (k <= cumulative) return BinRepresentative(b.index);
  }
  for (std::size_t j = 0; j < counts_.size(); ++j) {
    cumulative += counts_[j];
    if (k <= cumulative)
      return BinRepresentative(first_index_ + static_cast<std::int32_t>(j));
  }
  throw std::logic_error("QuantileSketch: the bins hold fewer values than count()");
}

std::int32_t QuantileSketch::BinIndex(double magnitude) {
  if (!std::isfinite(magnitude) || !(magnitude > 0.0)) {
    throw std::invalid_argument("QuantileSketch::BinIndex: magnitude = " +
                                Str(magnitude) + " (must be finite and > 0)");
  }
  // |log(v) / log(gamma)| <= 74444 for every finite v > 0: fits int32.
  return kFastBinIndex(magnitude);
}

double QuantileSketch::BinRepresentative(std::int32_t index) {
  if (index < kMinBinIndex || index > kMaxBinIndex) {
    throw std::invalid_argument(
        "QuantileSketch::BinRepresentative: index = " + std::to_string(index) +
        " is outside [" + std::to_string(kMinBinIndex) + ", " +
        std::to_string(kMaxBinIndex) + "]");
  }
  // r = (1 - alpha) gamma^i = exp(i log(gamma) + log(1 - alpha)), in one exp so that
  // the top bin, whose gamma^i overflows, still gives a number to clamp. Using the
  // same log(gamma) as BinIndex keeps r in the bin BinIndex actually uses; the error
  // of the exponent (<= |i log(gamma)| * 2^-53 ~ 1e-13) is the "few ulps".
  const double r = std::exp(index * LogGamma() + LogRepresentativeOffset());
  return std::min(r, std::numeric_limits<double>::max());
}

QuantileSketch QuantileSketch::FromParts(std::vector<double> exact_values,
                                         std::int64_t zero_count, std::vector<Bin> bins) {
  CheckZeroCount(zero_count);
  QuantileSketch sketch;
  if (zero_count == 0 && bins.empty()) {
    CheckExactForm(exact_values);
    sketch.exact_values_ = std::move(exact_values);
    return sketch;
  }
  CheckNoExactValues(exact_values);
  sketch.histogram_count_ = CheckHistogramForm(zero_count, bins);
  sketch.binned_ = true;
  sketch.zero_count_ = zero_count;
  sketch.sparse_bins_ = std::move(bins);
  return sketch;
}

QuantileSketch QuantileSketch::FromBitRuns(std::vector<double> exact_values,
                                           std::int64_t zero_count, BitRuns bins) {
  if (bins.empty()) {
    return FromParts(std::move(exact_values), zero_count, std::vector<Bin>{});
  }
  CheckZeroCount(zero_count);
  CheckNoExactValues(exact_values);
  // Each count within 2^53 already: the bits of a string.
  if (zero_count > kMaxCount - bins.total()) {
    throw std::invalid_argument(
        "QuantileSketch::FromBitRuns: the total count exceeds 2^53 with zero_count = " +
        std::to_string(zero_count));
  }
  QuantileSketch sketch;
  sketch.histogram_count_ = zero_count + bins.total();
  sketch.binned_ = true;
  sketch.zero_count_ = zero_count;
  sketch.bit_runs_ = std::move(bins);
  return sketch;
}

// Bins every exact value; the sketch stays a histogram from here on (its count only
// grows, so it never again fits the exact capacity).
void QuantileSketch::ConvertToHistogram() {
  binned_ = true;
  const std::vector<double> values = std::move(exact_values_);
  exact_values_ = {};  // frees the capacity too
  for (const double v : values) AddToHistogram(v);
}

void QuantileSketch::AddToHistogram(double magnitude) {
  if (magnitude == 0.0) {  // +0 and -0
    ++zero_count_;
  } else {
    const std::int32_t index = kFastBinIndex(magnitude);
    // Below first_index_ the difference wraps to beyond the size: one comparison.
    const auto offset = static_cast<std::size_t>(
        static_cast<std::uint32_t>(index) - static_cast<std::uint32_t>(first_index_));
    if (offset < counts_.size()) {
      ++counts_[offset];
    } else {
      CountBin(index, 1);
    }
  }
  ++histogram_count_;
}

}  // namespace mpcal::experiments
