#include "experiments/engine/quantile_sketch.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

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

// log(2 / (gamma + 1)) = log(1 - alpha): the representative's offset below the
// bin's upper edge, in the log domain.
double LogRepresentativeOffset() {
  static const double offset = std::log1p(-QuantileSketch::kRelativeAccuracy);
  return offset;
}

// The bins of a sorted run of magnitudes; its zeros go to *zeros. The run is
// sorted, so its bin indexes are non-decreasing if log() is monotone; sorting them
// anyway makes the result canonical without relying on that.
std::vector<Bin> BinsOf(const std::vector<double>& values, std::int64_t* zeros) {
  std::vector<std::int32_t> indexes;
  indexes.reserve(values.size());
  *zeros = 0;
  for (double v : values) {
    if (v == 0.0) {
      ++*zeros;
    } else {
      indexes.push_back(QuantileSketch::BinIndex(v));
    }
  }
  std::sort(indexes.begin(), indexes.end());
  std::vector<Bin> bins;
  for (std::int32_t i : indexes) {
    if (bins.empty() || bins.back().index != i) bins.push_back({i, 0});
    ++bins.back().count;
  }
  return bins;
}

// The sorted union of two sparse histograms, counts of a shared index added. Integer
// addition is exact, so the result does not depend on which operand is which.
std::vector<Bin> MergeBins(const std::vector<Bin>& a, const std::vector<Bin>& b) {
  std::vector<Bin> merged;
  merged.reserve(a.size() + b.size());
  auto i = a.begin(), j = b.begin();
  while (i != a.end() || j != b.end()) {
    if (j == b.end() || (i != a.end() && i->index < j->index)) {
      merged.push_back(*i++);
    } else if (i == a.end() || j->index < i->index) {
      merged.push_back(*j++);
    } else {
      merged.push_back({i->index, i->count + j->count});
      ++i;
      ++j;
    }
  }
  return merged;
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

void CheckBin(const std::vector<Bin>& bins, std::size_t i) {
  const std::string where = "QuantileSketch::FromParts: bins[" + std::to_string(i) + "]";
  const Bin& b = bins[i];
  if (b.index < QuantileSketch::kMinBinIndex || b.index > QuantileSketch::kMaxBinIndex) {
    throw std::invalid_argument(where + ".index = " + std::to_string(b.index) +
                                " is outside [" +
                                std::to_string(QuantileSketch::kMinBinIndex) + ", " +
                                std::to_string(QuantileSketch::kMaxBinIndex) + "]");
  }
  if (i > 0 && b.index <= bins[i - 1].index) {
    throw std::invalid_argument(where + ".index = " + std::to_string(b.index) +
                                " is not above bins[" + std::to_string(i - 1) +
                                "].index = " + std::to_string(bins[i - 1].index) +
                                " (must be strictly ascending)");
  }
  if (b.count < 1) {
    throw std::invalid_argument(where + ".count = " + std::to_string(b.count) +
                                " (must be >= 1)");
  }
}

// The total count of a histogram read from outside, after checking it.
std::int64_t CheckHistogramForm(std::int64_t zero_count, const std::vector<Bin>& bins) {
  const std::string where = "QuantileSketch::FromParts: ";
  std::int64_t total = zero_count;  // <= kMaxCount throughout: no overflow below
  if (total > QuantileSketch::kMaxCount) {
    throw std::invalid_argument(where + "zero_count = " + std::to_string(zero_count) +
                                " exceeds 2^53");
  }
  for (std::size_t i = 0; i < bins.size(); ++i) {
    CheckBin(bins, i);
    if (bins[i].count > QuantileSketch::kMaxCount - total) {
      throw std::invalid_argument(where + "the total count exceeds 2^53 at bins[" +
                                  std::to_string(i) + "]");
    }
    total += bins[i].count;
  }
  if (total <= QuantileSketch::kExactCapacity) {
    throw std::invalid_argument(where + "a histogram with total count " +
                                std::to_string(total) + " <= the exact capacity " +
                                std::to_string(QuantileSketch::kExactCapacity) +
                                " (such a sketch is always exact)");
  }
  return total;
}

void CheckCount(std::int64_t total) {
  if (total > QuantileSketch::kMaxCount) {
    throw std::overflow_error("QuantileSketch: the count " + std::to_string(total) +
                              " would exceed 2^53");
  }
}

}  // namespace

void QuantileSketch::Add(double magnitude) {
  if (!std::isfinite(magnitude) || magnitude < 0.0) {
    throw std::invalid_argument("QuantileSketch::Add: magnitude = " + Str(magnitude) +
                                " (must be finite and >= 0)");
  }
  if (magnitude == 0.0) magnitude = 0.0;  // -0 -> +0: one bit pattern per value
  CheckCount(count() + 1);
  if (exact() && count() < kExactCapacity) {
    // Once per block: its trial loop then never reallocates.
    if (exact_values_.capacity() == 0) exact_values_.reserve(kExactCapacity);
    exact_values_.insert(
        std::upper_bound(exact_values_.begin(), exact_values_.end(), magnitude),
        magnitude);
    return;
  }
  if (exact()) ConvertToHistogram();
  AddToHistogram(magnitude);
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
  if (exact() && other.exact() && total <= kExactCapacity) {
    std::vector<double> merged;
    merged.reserve(kExactCapacity);
    std::merge(exact_values_.begin(), exact_values_.end(), other.exact_values_.begin(),
               other.exact_values_.end(), std::back_inserter(merged));
    exact_values_ = std::move(merged);
    return;
  }
  if (exact()) ConvertToHistogram();
  if (other.exact()) {
    std::int64_t zeros = 0;
    const std::vector<Bin> other_bins = BinsOf(other.exact_values_, &zeros);
    zero_count_ += zeros;
    bins_ = MergeBins(bins_, other_bins);
  } else {
    zero_count_ += other.zero_count_;
    bins_ = MergeBins(bins_, other.bins_);
  }
  histogram_count_ = total;
}

std::int64_t QuantileSketch::count() const {
  return exact() ? static_cast<std::int64_t>(exact_values_.size()) : histogram_count_;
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
  for (const Bin& bin : bins_) {
    cumulative += bin.count;
    if (k <= cumulative) return BinRepresentative(bin.index);
  }
  throw std::logic_error("QuantileSketch: the bins hold fewer values than count()");
}

std::int32_t QuantileSketch::BinIndex(double magnitude) {
  if (!std::isfinite(magnitude) || !(magnitude > 0.0)) {
    throw std::invalid_argument("QuantileSketch::BinIndex: magnitude = " +
                                Str(magnitude) + " (must be finite and > 0)");
  }
  // |log(v) / log(gamma)| <= 74444 for every finite v > 0: fits int32.
  return static_cast<std::int32_t>(std::ceil(std::log(magnitude) / LogGamma()));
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
  if (zero_count < 0) {
    throw std::invalid_argument("QuantileSketch::FromParts: zero_count = " +
                                std::to_string(zero_count) + " (must be >= 0)");
  }
  QuantileSketch sketch;
  if (zero_count == 0 && bins.empty()) {
    CheckExactForm(exact_values);
    sketch.exact_values_ = std::move(exact_values);
    return sketch;
  }
  if (!exact_values.empty()) {
    throw std::invalid_argument(
        "QuantileSketch::FromParts: " + std::to_string(exact_values.size()) +
        " exact values and a histogram at once (a sketch is "
        "one or the other)");
  }
  sketch.histogram_count_ = CheckHistogramForm(zero_count, bins);
  sketch.zero_count_ = zero_count;
  sketch.bins_ = std::move(bins);
  return sketch;
}

// Bins every exact value; the sketch stays a histogram from here on (its count only
// grows, so it never again fits the exact capacity).
void QuantileSketch::ConvertToHistogram() {
  histogram_count_ = static_cast<std::int64_t>(exact_values_.size());
  bins_ = BinsOf(exact_values_, &zero_count_);
  exact_values_ = {};  // frees the capacity too
}

void QuantileSketch::AddToHistogram(double magnitude) {
  if (magnitude == 0.0) {
    ++zero_count_;
    ++histogram_count_;
    return;
  }
  const std::int32_t i = BinIndex(magnitude);
  const auto it =
      std::lower_bound(bins_.begin(), bins_.end(), i,
                       [](const Bin& b, std::int32_t x) { return b.index < x; });
  if (it != bins_.end() && it->index == i) {
    ++it->count;
  } else {
    bins_.insert(it, Bin{i, 1});
  }
  ++histogram_count_;  // after the insert, which may throw
}

}  // namespace mpcal::experiments
