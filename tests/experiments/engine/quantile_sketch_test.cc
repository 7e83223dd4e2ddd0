// SPDX-License-Identifier: BSD-3-Clause
// The quantile sketch (quantile_sketch.h): exact order statistics up to the exact
// capacity, within alpha relative beyond it, the same bits for any merge order, and
// refusal of bad input with a reason.
#include "experiments/engine/quantile_sketch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/experiments/engine/sketch_checks.h"

namespace mpcal::experiments {
namespace {

using Bin = QuantileSketch::Bin;
constexpr double kAlpha = QuantileSketch::kRelativeAccuracy;
// The stated guarantee |v - x| <= alpha x, plus room for rounding: tolerance
// alpha (1 + 1e-12) x, i.e. 5e-15 x of slack. The rounding is that of log(x), of
// i log(gamma) and of exp(), each ~|ln x| ulps of the log domain: ~2e-15 for the
// test data here (|ln x| <= 7), so 1e-12 of alpha covers it.
constexpr double kTolerance = kAlpha * (1.0 + 1e-12);

// Over the whole double range |ln x| reaches 745 and the same rounding is
// 4 |ln x| eps ~ 1e-13 relative, far beyond 1e-12 of alpha: the slack then grows
// with |ln x| (8 rather than 4 for glibc's < 1 ulp log and exp).
double WideRangeTolerance(double x) {
  const double eps = std::numeric_limits<double>::epsilon();
  return kAlpha * x + 8.0 * eps * (std::abs(std::log(x)) + 1.0) * x;
}

// |x| of standard normals: test data only, exact bits do not matter here.
std::vector<double> AbsNormal(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(std::abs(z(rng)));
  return x;
}

// Log-uniform over [1e-3, 1e3] (six decades), every `zero_every`-th value an exact
// zero (0: none).
std::vector<double> SixDecades(int n, std::uint64_t seed, int zero_every) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) {
    const double v = std::pow(10.0, u(rng));
    x.push_back(zero_every > 0 && i % zero_every == 0 ? 0.0 : v);
  }
  return x;
}

QuantileSketch SketchOf(const std::vector<double>& x) {
  QuantileSketch s;
  for (double v : x) s.Add(v);
  return s;
}

// The nearest-rank order statistic x_(k), k = max(1, ceil(num n / den)), of a sorted
// vector; computed here in doubles (exact for these small n and den).
double OrderStatistic(const std::vector<double>& sorted, std::int64_t num,
                      std::int64_t den) {
  const auto n = static_cast<double>(sorted.size());
  const auto k = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(
             std::ceil(static_cast<double>(num) * n / static_cast<double>(den))));
  return sorted[static_cast<std::size_t>(k - 1)];
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// The message of the std::invalid_argument f throws; "" if it throws none.
std::string InvalidArgumentMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// x_(k) of a sorted run, k = max(1, ceil(num n / 1000)), from the definition with
// integer arithmetic (n <= 1024, so no overflow).
double PerMille(const std::vector<double>& sorted, std::int64_t num) {
  const auto n = static_cast<std::int64_t>(sorted.size());
  const std::int64_t k = std::max<std::int64_t>(1, (num * n + 999) / 1000);
  return sorted[static_cast<std::size_t>(k - 1)];
}

TEST(QuantileSketch, ExactOnRunsUpToTheCapacity) {
  std::vector<double> x = AbsNormal(1000, 11);
  const QuantileSketch s = SketchOf(x);
  std::sort(x.begin(), x.end());
  ASSERT_TRUE(s.exact());
  ASSERT_EQ(s.count(), 1000);
  EXPECT_EQ(s.exact_values(), x);
  for (std::int64_t k = 0; k <= 1000; ++k) {  // p0 ... p50, p90, p99, p99.9, p100
    EXPECT_EQ(s.Quantile(k, 1000), PerMille(x, k)) << "k = " << k;
  }
  EXPECT_EQ(s.Quantile(0, 1), x.front());
  EXPECT_EQ(s.Quantile(1, 1), x.back());
  EXPECT_FALSE(QuantileSketch{}.Quantile(1, 2).has_value());
  // With n = 1000 every k n / 1000 is an integer; n = 997 exercises the ceil.
  std::vector<double> y = AbsNormal(997, 21);
  const QuantileSketch t = SketchOf(y);
  std::sort(y.begin(), y.end());
  for (std::int64_t k = 0; k <= 1000; ++k) {
    EXPECT_EQ(t.Quantile(k, 1000), PerMille(y, k)) << "k = " << k;
  }
}

TEST(QuantileSketch, HistogramWithinAlphaOfTheExactOrderStatistic) {
  std::vector<double> x = SixDecades(100000, 12, 20000);  // 5 exact zeros
  const QuantileSketch s = SketchOf(x);
  std::sort(x.begin(), x.end());
  ASSERT_FALSE(s.exact());
  ASSERT_EQ(s.count(), 100000);
  EXPECT_EQ(s.zero_count(), 5);
  // Six decades at ~230 bins per decade: the sketch is far smaller than the data.
  EXPECT_LE(s.bins().size(), 6u * 231u + 2u);
  const std::vector<std::pair<std::int64_t, std::int64_t>> qs = {
      {5, 100}, {1, 2}, {9, 10}, {95, 100}, {99, 100}, {999, 1000}, {1, 1}};
  for (const auto& [num, den] : qs) {
    const double exact = OrderStatistic(x, num, den);
    const double v = s.Quantile(num, den).value();
    EXPECT_LE(std::abs(v - exact), kTolerance * exact)
        << "q = " << num << "/" << den << ": " << v << " against " << exact;
  }
  // The rank is exact, so the lowest ranks are the zeros, returned as exactly 0.
  EXPECT_EQ(Bits(s.Quantile(0, 1).value()), Bits(0.0));
  EXPECT_EQ(Bits(s.Quantile(5, 100000).value()), Bits(0.0));
  EXPECT_GT(s.Quantile(6, 100000).value(), 0.0);
}

TEST(QuantileSketch, BinEdgesAndRepresentatives) {
  EXPECT_EQ(QuantileSketch::BinIndex(1.0), 0);  // log(1) = 0 exactly: bin (1/gamma, 1]
  EXPECT_EQ(QuantileSketch::BinIndex(std::nextafter(1.0, 2.0)), 1);
  EXPECT_EQ(QuantileSketch::BinIndex(std::nextafter(1.0, 0.0)), 0);
  EXPECT_EQ(QuantileSketch::BinIndex(std::numeric_limits<double>::max()),
            QuantileSketch::kMaxBinIndex);
  EXPECT_EQ(QuantileSketch::BinIndex(std::numeric_limits<double>::denorm_min()),
            QuantileSketch::kMinBinIndex);
  // The top bin's representative overflows before the clamp; clamped, it is still
  // within alpha of DBL_MAX.
  const double top = QuantileSketch::BinRepresentative(QuantileSketch::kMaxBinIndex);
  const double max = std::numeric_limits<double>::max();
  EXPECT_TRUE(std::isfinite(top));
  EXPECT_LE(max - top, kAlpha * max);
  // Every value lies in its bin, gamma^(i-1) < v <= gamma^i (edges in long double,
  // 1e-12 relative of slack for rounding: off by one bin would miss by 1%), and its
  // representative within alpha of it, over the whole normal range.
  const long double log_gamma =
      std::log(static_cast<long double>(QuantileSketch::kGamma));
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-307.0, 308.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const double v = std::pow(10.0, u(rng));
    const std::int32_t i = QuantileSketch::BinIndex(v);
    const long double lower = std::exp((i - 1) * log_gamma);
    const long double upper = std::exp(i * log_gamma);
    EXPECT_GT(v, lower * (1.0L - 1e-12L)) << v;
    EXPECT_LE(v, upper * (1.0L + 1e-12L)) << v;
    const double r = QuantileSketch::BinRepresentative(i);
    EXPECT_LE(std::abs(r - v), WideRangeTolerance(v)) << v;
  }
}

// BinIndex bins most values without log() (quantile_sketch.cc) and must give exactly
// the bins of its definition, i = ceil(log(v) / log(gamma)), which committed
// histograms hold: on doubles drawn uniformly over their bit patterns (every binade,
// subnormals too), on the values next to the edges of bins across the range (where
// the shortcut must give way to the definition), and on the powers of two, whose
// mantissa is the first of its table.
TEST(QuantileSketch, BinIndexIsItsDefinitionToTheBit) {
  const double log_gamma = std::log(QuantileSketch::kGamma);
  const auto definition = [&](double v) {
    return static_cast<std::int32_t>(std::ceil(std::log(v) / log_gamma));
  };
  std::mt19937_64 rng(29);
  int checked = 0;
  for (int k = 0; k < 200000; ++k) {
    const double v = std::bit_cast<double>(rng() >> 1);  // sign bit clear
    if (!std::isfinite(v) || v == 0.0) continue;
    ASSERT_EQ(QuantileSketch::BinIndex(v), definition(v)) << v;
    ++checked;
  }
  EXPECT_GT(checked, 199000);  // only the exponent 2047 (inf, NaN): 1 in 2048
  for (std::int32_t i = QuantileSketch::kMinBinIndex + 1;
       i <= QuantileSketch::kMaxBinIndex; i += 97) {
    double v = std::exp(i * log_gamma);  // an edge, to within ulps
    if (!std::isfinite(v) || v == 0.0) continue;
    for (int step = 0; step < 4; ++step) v = std::nextafter(v, 0.0);
    for (int step = 0; step < 8 && v > 0.0; ++step, v = std::nextafter(v, 1e308)) {
      ASSERT_EQ(QuantileSketch::BinIndex(v), definition(v)) << v;
    }
  }
  for (int e = -1074; e <= 1023; ++e) {
    const double v = std::ldexp(1.0, e);
    ASSERT_EQ(QuantileSketch::BinIndex(v), definition(v)) << v;
  }
}

// 5000 values in blocks of 256 (the last one short), the way the engine cuts trials.
std::vector<QuantileSketch> Blocks(const std::vector<double>& x, std::size_t size) {
  std::vector<QuantileSketch> blocks;
  for (std::size_t i = 0; i < x.size(); i += size) {
    QuantileSketch b;
    for (std::size_t j = i; j < std::min(x.size(), i + size); ++j) b.Add(x[j]);
    blocks.push_back(b);
  }
  return blocks;
}

QuantileSketch Tree(const std::vector<QuantileSketch>& blocks, std::size_t begin,
                    std::size_t end) {
  if (end - begin == 1) return blocks[begin];
  const std::size_t mid = begin + (end - begin) / 2;
  QuantileSketch left = Tree(blocks, begin, mid);
  left.Merge(Tree(blocks, mid, end));
  return left;
}

TEST(QuantileSketch, SameBitsForAnyMergeOrder) {
  std::vector<double> x = SixDecades(5000, 14, 700);
  x[100] = x[101];  // a duplicate
  const std::vector<QuantileSketch> blocks = Blocks(x, 256);
  ASSERT_EQ(blocks.size(), 20u);

  QuantileSketch left_to_right;  // ((b0 + b1) + b2) + ... + b19
  for (const QuantileSketch& b : blocks) left_to_right.Merge(b);
  QuantileSketch right_to_left = blocks.back();  // b0 + (b1 + (... + b19))
  for (std::size_t i = blocks.size() - 1; i-- > 0;) {
    QuantileSketch acc = blocks[i];
    acc.Merge(right_to_left);
    right_to_left = acc;
  }
  const QuantileSketch tree = Tree(blocks, 0, blocks.size());
  const QuantileSketch one_by_one = SketchOf(x);

  ASSERT_FALSE(one_by_one.exact());
  for (const QuantileSketch* s :
       std::vector<const QuantileSketch*>{&left_to_right, &right_to_left, &tree}) {
    EXPECT_EQ(*s, one_by_one);
    for (std::int64_t k = 0; k <= 1000; ++k) {
      EXPECT_EQ(Bits(s->Quantile(k, 1000).value()),
                Bits(one_by_one.Quantile(k, 1000).value()))
          << "k = " << k;
    }
  }
}

TEST(QuantileSketch, ExactMergeIsTheSortedUnion) {
  const std::vector<double> a = AbsNormal(400, 15), b = AbsNormal(500, 16);
  QuantileSketch ab = SketchOf(a), ba = SketchOf(b);
  ab.Merge(SketchOf(b));
  ba.Merge(SketchOf(a));
  std::vector<double> all = a;
  all.insert(all.end(), b.begin(), b.end());
  const QuantileSketch direct = SketchOf(all);
  EXPECT_TRUE(ab.exact());
  EXPECT_EQ(ab, direct);
  EXPECT_EQ(ba, direct);
  // Merging a sketch into itself doubles every value's multiplicity.
  QuantileSketch twice = SketchOf(a);
  twice.Merge(twice);
  std::vector<double> aa = a;
  aa.insert(aa.end(), a.begin(), a.end());
  EXPECT_EQ(twice, SketchOf(aa));
}

TEST(QuantileSketch, ConvertsWhenTheCountExceedsTheCapacity) {
  const std::vector<double> x = AbsNormal(1200, 17);
  QuantileSketch s;
  for (int i = 0; i < 1024; ++i) s.Add(x[static_cast<std::size_t>(i)]);
  EXPECT_TRUE(s.exact());
  EXPECT_EQ(s.count(), 1024);
  s.Add(x[1024]);
  EXPECT_FALSE(s.exact());
  EXPECT_EQ(s.count(), 1025);
  EXPECT_TRUE(s.exact_values().empty());
  std::int64_t binned = s.zero_count();
  for (const Bin& b : s.bins()) binned += b.count;
  EXPECT_EQ(binned, 1025);

  // 600 + 600 > 1024 converts both; 512 + 512 = 1024 stays exact.
  QuantileSketch first = SketchOf({x.begin(), x.begin() + 600});
  first.Merge(SketchOf({x.begin() + 600, x.end()}));
  EXPECT_FALSE(first.exact());
  EXPECT_EQ(first, SketchOf(x));
  QuantileSketch half = SketchOf({x.begin(), x.begin() + 512});
  half.Merge(SketchOf({x.begin() + 512, x.begin() + 1024}));
  EXPECT_TRUE(half.exact());
  EXPECT_EQ(half.count(), 1024);
  // Histogram + empty and empty + histogram leave the histogram as it is.
  QuantileSketch empty_first;
  empty_first.Merge(first);
  first.Merge(QuantileSketch{});
  EXPECT_EQ(empty_first, first);
}

TEST(QuantileSketch, NegativeZeroIsStoredAsZero) {
  QuantileSketch s;
  s.Add(-0.0);
  ASSERT_EQ(s.count(), 1);
  EXPECT_EQ(Bits(s.exact_values()[0]), Bits(0.0));
}

TEST(QuantileSketch, RefusesBadValuesAndFractions) {
  QuantileSketch s;
  EXPECT_TRUE(Contains(
      InvalidArgumentMessage([&] { s.Add(std::numeric_limits<double>::quiet_NaN()); }),
      "nan"));
  EXPECT_TRUE(Contains(InvalidArgumentMessage([&] { s.Add(-1.0); }), "-1"));
  EXPECT_TRUE(Contains(
      InvalidArgumentMessage([&] { s.Add(std::numeric_limits<double>::infinity()); }),
      "inf"));
  EXPECT_TRUE(s.empty());  // nothing was added
  s.Add(1.0);
  // Pairs, not a structured binding: clang 14 (the sanitizer build) cannot capture
  // one in a lambda.
  for (const std::pair<std::int64_t, std::int64_t>& fraction :
       std::vector<std::pair<std::int64_t, std::int64_t>>{
           {1, 0}, {-1, 2}, {3, 2}, {0, -1}}) {
    EXPECT_TRUE(Contains(InvalidArgumentMessage(
                             [&] { (void)s.Quantile(fraction.first, fraction.second); }),
                         "numerator / denominator"))
        << fraction.first << "/" << fraction.second;
  }
  // A bad fraction is refused even when there is nothing to answer.
  EXPECT_FALSE(
      InvalidArgumentMessage([] { (void)QuantileSketch{}.Quantile(2, 1); }).empty());
  EXPECT_TRUE(Contains(InvalidArgumentMessage([] { QuantileSketch::BinIndex(0.0); }),
                       "must be finite and > 0"));
}

TEST(QuantileSketch, RefusesBadParts) {
  const auto message = [](std::vector<double> v, std::int64_t z, std::vector<Bin> b) {
    return InvalidArgumentMessage([&] { QuantileSketch::FromParts(v, z, b); });
  };
  EXPECT_TRUE(Contains(message({1.0, 0.5}, 0, {}), "sorted ascending"));
  EXPECT_TRUE(Contains(message({-0.0}, 0, {}), "finite and >= +0"));
  EXPECT_TRUE(Contains(message({std::numeric_limits<double>::infinity()}, 0, {}),
                       "finite and >= +0"));
  EXPECT_TRUE(Contains(message(std::vector<double>(1025, 1.0), 0, {}), "capacity"));
  EXPECT_TRUE(Contains(message({}, 0, {{1, 600}, {1, 600}}), "strictly ascending"));
  EXPECT_TRUE(Contains(message({}, 0, {{2, 600}, {1, 600}}), "strictly ascending"));
  EXPECT_TRUE(Contains(message({}, 1100, {{3, 0}}), "must be >= 1"));
  EXPECT_TRUE(Contains(message({}, 1100, {{3, -1}}), "must be >= 1"));
  EXPECT_TRUE(Contains(message({1.0}, 0, {{0, 2000}}), "at once"));
  EXPECT_TRUE(Contains(message({1.0}, 2000, {}), "at once"));
  EXPECT_TRUE(Contains(message({}, -1, {}), "zero_count"));
  EXPECT_TRUE(
      Contains(message({}, 0, {{QuantileSketch::kMaxBinIndex + 1, 2000}}), "outside"));
  EXPECT_TRUE(
      Contains(message({}, 0, {{QuantileSketch::kMinBinIndex - 1, 2000}}), "outside"));
}

// Blocks binned from the start (what the engine does for a run of more than
// kExactCapacity values) end in the same histogram as exact blocks merged, in any
// order; an exact sketch merged into a binned one is binned, and a binned sketch of
// few values reads back from its parts as itself.
TEST(QuantileSketch, BinnedBlocksEndInTheSameHistogram) {
  const std::vector<double> x = SixDecades(5000, 23, 10);
  QuantileSketch exact_blocks, binned_blocks, reversed;
  std::vector<QuantileSketch> blocks;
  for (std::size_t b = 0; b < x.size(); b += 256) {
    QuantileSketch e, h;
    h.StartBinned();
    for (std::size_t i = b; i < std::min(x.size(), b + 256); ++i) {
      e.Add(x[i]);
      h.Add(x[i]);
    }
    EXPECT_FALSE(h.exact());
    exact_blocks.Merge(e);
    binned_blocks.Merge(h);
    blocks.push_back(h);
  }
  for (auto it = blocks.rbegin(); it != blocks.rend(); ++it) reversed.Merge(*it);
  EXPECT_EQ(binned_blocks, exact_blocks);
  EXPECT_EQ(reversed, exact_blocks);
  const QuantileSketch& small = blocks.front();
  EXPECT_EQ(
      QuantileSketch::FromParts(small.exact_values(), small.zero_count(), small.bins()),
      small);
  QuantileSketch mixed = blocks.front();
  mixed.Merge(SketchOf({1.0, 2.0}));
  EXPECT_FALSE(mixed.exact());
  EXPECT_EQ(mixed.count(), 258);
  EXPECT_THROW(mixed.StartBinned(), std::logic_error);
}

TEST(QuantileSketch, RoundTripsThroughItsParts) {
  const std::vector<QuantileSketch> sketches = {
      QuantileSketch{}, SketchOf(AbsNormal(700, 18)), SketchOf(SixDecades(3000, 19, 50)),
      QuantileSketch::FromParts({}, 2000, {})};  // a histogram of zeros only
  for (const QuantileSketch& x : sketches) {
    const QuantileSketch y =
        QuantileSketch::FromParts(x.exact_values(), x.zero_count(), x.bins());
    EXPECT_EQ(y, x);
    EXPECT_EQ(y.count(), x.count());
    EXPECT_EQ(y.exact(), x.exact());
  }
}

// A histogram FromParts made (a block rank 0 received, kept as its sparse bins) is
// the histogram it came from in every use: merged into a dense one, merged into,
// added to, merged into itself, its quantiles, and ==.
TEST(QuantileSketch, AHistogramFromItsPartsActsAsTheOneItCameFrom) {
  QuantileSketch block;
  block.StartBinned();
  for (const double v : SixDecades(300, 29, 7)) block.Add(v);
  const QuantileSketch read =
      QuantileSketch::FromParts({}, block.zero_count(), block.bins());
  ExpectActsAsTheSketch(read, block, SketchOf(AbsNormal(2000, 30)));
  // Into the sparse one: exact values.
  QuantileSketch into = read, expected = block;
  into.Merge(SketchOf({0.5, 0.0, 7.0}));
  expected.Merge(SketchOf({0.5, 0.0, 7.0}));
  EXPECT_EQ(into, expected);
  // The same count with the top bin one higher is another histogram, either way.
  std::vector<Bin> shifted = block.bins();
  ++shifted.back().index;
  const QuantileSketch other = QuantileSketch::FromParts({}, block.zero_count(), shifted);
  EXPECT_EQ(other.count(), block.count());
  EXPECT_FALSE(other == block);
  EXPECT_FALSE(block == other);
}

TEST(QuantileSketch, CountsBeyondTwoToThe53AreRefused) {
  const std::int64_t max = QuantileSketch::kMaxCount;
  QuantileSketch full = QuantileSketch::FromParts({}, max, {});
  EXPECT_EQ(full.Quantile(999, 1000), 0.0);  // the rank arithmetic holds at 2^53
  EXPECT_THROW(full.Add(1.0), std::overflow_error);
  EXPECT_EQ(full.count(), max);  // unchanged
  QuantileSketch one;
  one.Add(1.0);
  EXPECT_THROW(full.Merge(one), std::overflow_error);
  EXPECT_TRUE(Contains(InvalidArgumentMessage([&] {
                         QuantileSketch::FromParts({}, max - 1, {{0, 2}});
                       }),
                       "exceeds 2^53"));
  // ceil(num * count / den) whose num * (count mod den) would overflow int64.
  // With count 3: (2^63 - 2) * 3 overflows; 2^62 / 2^62 is reduced to 1 / 1 first.
  one.Add(2.0);
  one.Add(3.0);
  const std::int64_t big = std::numeric_limits<std::int64_t>::max();
  EXPECT_TRUE(Contains(InvalidArgumentMessage([&] { (void)one.Quantile(big - 1, big); }),
                       "overflows"));
  EXPECT_EQ(one.Quantile(std::int64_t{1} << 62, std::int64_t{1} << 62), 3.0);
}

}  // namespace
}  // namespace mpcal::experiments
