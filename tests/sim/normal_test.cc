// SPDX-License-Identifier: BSD-3-Clause
#include "sim/normal.h"

#include <Random123/philox.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace mpcal::sim {
namespace {

// Statistical tolerances are k standard errors of the statistic under the exact
// normal law, k = 5 (a false alarm per test has probability ~6e-7). Standard
// errors of the sample mean, variance, skewness and excess kurtosis of n normal
// draws: 1/sqrt(n), sqrt(2/n), sqrt(6/n), sqrt(24/n); of a frequency p:
// sqrt(p (1 - p) / n). Seeds are fixed for reproducibility, never tuned.
constexpr double kK = 5.0;

constexpr RandomKey kKey{20240601u, 7u};
constexpr StreamId kStream{3, 1, StreamTag::kWhiteRaw};

struct Moments {
  double mean = 0, variance = 0, skewness = 0, excess_kurtosis = 0;
};

template <typename T>
Moments ComputeMoments(const std::vector<T>& x) {
  const double n = static_cast<double>(x.size());
  double mean = 0;
  for (T v : x) mean += v;
  mean /= n;
  double m2 = 0, m3 = 0, m4 = 0;
  for (T v : x) {
    const double d = v - mean;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m3 /= n;
  m4 /= n;
  return {mean, m2, m3 / std::pow(m2, 1.5), m4 / (m2 * m2) - 3.0};
}

template <typename T>
void ExpectStandardNormal(const std::vector<T>& x) {
  const double n = static_cast<double>(x.size());
  const Moments m = ComputeMoments(x);
  EXPECT_NEAR(m.mean, 0.0, kK / std::sqrt(n));
  EXPECT_NEAR(m.variance, 1.0, kK * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.skewness, 0.0, kK * std::sqrt(6.0 / n));
  EXPECT_NEAR(m.excess_kurtosis, 0.0, kK * std::sqrt(24.0 / n));
  for (double t : {2.0, 3.0, 4.0}) {
    const double p = std::erfc(t / std::sqrt(2.0));  // P(|z| > t), exact normal
    const auto count =
        std::count_if(x.begin(), x.end(), [t](T v) { return std::abs(v) > t; });
    EXPECT_NEAR(static_cast<double>(count) / n, p, kK * std::sqrt(p * (1 - p) / n))
        << "P(|z| > " << t << ")";
  }
}

std::vector<double> Precise(const RandomKey& key, const StreamId& stream, std::size_t n,
                            std::uint32_t first_block = 0) {
  std::vector<double> x(n);
  PreciseNormals(key, stream, first_block, x);
  return x;
}

std::vector<float> Fast(const RandomKey& key, const StreamId& stream, std::size_t n,
                        std::uint32_t first_block = 0) {
  std::vector<float> x(n);
  FastNormals(key, stream, first_block, x);
  return x;
}

template <typename T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <typename T>
long CountEqual(const std::vector<T>& a, const std::vector<T>& b) {
  long equal = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) equal += a[i] == b[i];
  return equal;
}

TEST(NormalTest, PreciseIsStandardNormal) {
  const std::vector<double> x = Precise(kKey, kStream, std::size_t{1} << 22);
  ExpectStandardNormal(x);
  const double bound = std::sqrt(106.0 * std::numbers::ln2);  // documented max |z|
  EXPECT_TRUE(
      std::all_of(x.begin(), x.end(), [&](double v) { return std::abs(v) <= bound; }));
}

TEST(NormalTest, FastIsStandardNormal) {
  const std::vector<float> x = Fast(kKey, kStream, std::size_t{1} << 23);
  ExpectStandardNormal(x);
  const double bound = std::sqrt(64.0 * std::numbers::ln2) * (1 + 1e-6);  // max |z|
  EXPECT_TRUE(
      std::all_of(x.begin(), x.end(), [&](float v) { return std::abs(v) <= bound; }));
}

// Block b of Random123's own Philox4x32-10, for the reference computations below.
r123::Philox4x32::ctr_type PhiloxWords(const RandomKey& key, const StreamId& s,
                                       std::uint32_t block) {
  const r123::Philox4x32 philox;
  return philox({{block, s.position, s.sensor, static_cast<std::uint32_t>(s.tag)}},
                {{key.seed, key.trial}});
}

TEST(NormalTest, PreciseMatchesDocumentedFormulaOnRandom123) {
  const std::vector<double> x = Precise(kKey, kStream, 1001);
  for (std::uint32_t b = 0; 2 * b < x.size(); ++b) {
    const auto w = PhiloxWords(kKey, kStream, b);
    const auto open53 = [](std::uint32_t hi, std::uint32_t lo) {
      return (static_cast<double>(((std::uint64_t{hi} << 32) | lo) >> 12) + 0.5) *
             0x1p-52;
    };
    const double r = std::sqrt(-2.0 * std::log(open53(w[0], w[1])));
    const double theta = 2.0 * std::numbers::pi * open53(w[2], w[3]);
    ASSERT_EQ(x[2 * b], r * std::cos(theta)) << "block " << b;
    if (2 * b + 1 < x.size()) {
      ASSERT_EQ(x[2 * b + 1], r * std::sin(theta)) << "block " << b;
    }
  }
}

// Bitwise: FastNormals against Random123 words and the exported scalar pieces, and
// within 3e-7 (1 + |z|) of (BM) evaluated in double on the same u and theta.
TEST(NormalTest, FastMatchesDocumentedFormulaOnRandom123) {
  const std::vector<float> x = Fast(kKey, kStream, 4099, 5);
  double max_error = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto w = PhiloxWords(kKey, kStream, static_cast<std::uint32_t>(5 + i / 4));
    const std::size_t pair = (i % 4) / 2;
    const float u = FastUniform(w[2 * pair]);
    const float r = std::sqrt(-2.0f * FastLog(u));
    const SinCos sc = FastSinCos(w[2 * pair + 1]);
    ASSERT_EQ(x[i], i % 2 == 0 ? r * sc.cos : r * sc.sin) << "variate " << i;
    const double theta = 2 * std::numbers::pi *
                         (static_cast<double>(w[2 * pair + 1] >> 6) + 0.5) * 0x1p-26;
    const double exact = std::sqrt(-2.0 * std::log(static_cast<double>(u))) *
                         (i % 2 == 0 ? std::cos(theta) : std::sin(theta));
    max_error = std::max(max_error, std::abs(x[i] - exact) / (1 + std::abs(exact)));
  }
  EXPECT_LT(max_error, 3e-7);
}

TEST(NormalTest, EverySimdLevelGivesTheSameBits) {
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{255}, std::size_t{4096}, std::size_t{12301}}) {
    std::vector<float> baseline(n);
    FastNormals(SimdLevel::kBaseline, kKey, kStream, 11, baseline);
    for (int level = 1; level <= static_cast<int>(BestSimdLevel()); ++level) {
      std::vector<float> x(n);
      FastNormals(static_cast<SimdLevel>(level), kKey, kStream, 11, x);
      EXPECT_TRUE(SameBits(x, baseline)) << "level " << level << ", n " << n;
    }
  }
}

// A call's last part, short of a whole group, is drawn in one group of 16, 32, 48 or
// 64 lanes: every length up to beyond two groups, at every level, gives the prefix of
// one long call, so the group sizes do not show in the bits.
TEST(NormalTest, EveryLengthIsAPrefixOfALongCall) {
  const std::vector<float> whole = Fast(kKey, kStream, 1024, 7);
  for (int level = 0; level <= static_cast<int>(BestSimdLevel()); ++level) {
    for (std::size_t n = 1; n <= 2 * kFastNormalsGroup + 80; ++n) {
      std::vector<float> x(n);
      FastNormals(static_cast<SimdLevel>(level), kKey, kStream, 7, x);
      ASSERT_EQ(std::memcmp(x.data(), whole.data(), n * sizeof(float)), 0)
          << "level " << level << ", n " << n;
    }
  }
}

TEST(NormalTest, FastUniformRange) {
  EXPECT_EQ(FastUniform(0), 0x1p-32f);
  EXPECT_EQ(FastUniform(1), 0x1p-32f);
  EXPECT_EQ(FastUniform(2), 3 * 0x1p-32f);
  EXPECT_EQ(FastUniform(0xFFFFFFFFu), 1.0f);
  EXPECT_EQ(FastUniform(0x80000000u), 0.5f);  // 2^30 + 1/2 rounds to 2^30
}

// Floats in [2^-32, 1] with a stride of 61 ulps (4.4 million points), and 1.
TEST(NormalTest, FastLogAccuracy) {
  const std::uint32_t first = std::bit_cast<std::uint32_t>(0x1p-32f);
  const std::uint32_t last = std::bit_cast<std::uint32_t>(1.0f);
  double worst = 0;
  bool positive = false;
  for (std::uint32_t bits = first; bits < last; bits += 61) {
    const float u = std::bit_cast<float>(bits);
    const double exact = std::log(static_cast<double>(u));
    const float got = FastLog(u);
    positive = positive || got > 0.0f;
    worst = std::max(worst, std::abs(got - exact) / std::abs(exact));
  }
  EXPECT_LT(worst, 1e-7);  // documented: 8.1e-8 relative
  EXPECT_FALSE(positive);
  EXPECT_EQ(FastLog(1.0f), 0.0f);
}

// Every 7th of the 2^26 angles (9.6 million points).
TEST(NormalTest, FastSinCosAccuracy) {
  double worst_sin = 0, worst_cos = 0;
  for (std::uint32_t t = 0; t < (1u << 26); t += 7) {
    const double theta = 2 * std::numbers::pi * (t + 0.5) * 0x1p-26;
    const SinCos sc = FastSinCos(t << 6);
    worst_sin = std::max(worst_sin, std::abs(sc.sin - std::sin(theta)));
    worst_cos = std::max(worst_cos, std::abs(sc.cos - std::cos(theta)));
  }
  EXPECT_LT(worst_sin, 1e-7);  // documented: 9.3e-8
  EXPECT_LT(worst_cos, 1e-7);
  // The low 6 bits of the word do not move the angle.
  EXPECT_EQ(FastSinCos(0x12345640u).sin, FastSinCos(0x1234567Fu).sin);
}

TEST(NormalTest, SameKeyAndCounterGiveSameBits) {
  EXPECT_TRUE(SameBits(Precise(kKey, kStream, 999), Precise(kKey, kStream, 999)));
  EXPECT_TRUE(SameBits(Fast(kKey, kStream, 4097), Fast(kKey, kStream, 4097)));
  // A shorter request is a prefix of a longer one.
  const std::vector<float> long_run = Fast(kKey, kStream, 1000);
  const std::vector<float> short_run = Fast(kKey, kStream, 333);
  EXPECT_TRUE(std::equal(short_run.begin(), short_run.end(), long_run.begin()));
}

TEST(NormalTest, DifferentKeysAndCountersGiveDifferentValues) {
  const std::vector<float> base = Fast(kKey, kStream, 1024);
  const std::vector<StreamId> streams = {{4, 1, StreamTag::kWhiteRaw},
                                         {3, 0, StreamTag::kWhiteRaw},
                                         {3, 1, StreamTag::kWhiteAggregate}};
  for (const StreamId& s : streams) EXPECT_EQ(CountEqual(base, Fast(kKey, s, 1024)), 0);
  EXPECT_EQ(CountEqual(base, Fast(kKey, kStream, 1024, 256)), 0);  // other blocks
  EXPECT_EQ(CountEqual(base, Fast({kKey.seed + 1, kKey.trial}, kStream, 1024)), 0);
  EXPECT_EQ(CountEqual(base, Fast({kKey.seed, kKey.trial + 1}, kStream, 1024)), 0);
  const std::vector<double> precise = Precise(kKey, kStream, 1024);
  EXPECT_EQ(CountEqual(precise, Precise({kKey.seed, kKey.trial + 1}, kStream, 1024)), 0);
  EXPECT_EQ(CountEqual(precise, Precise(kKey, streams[0], 1024)), 0);
}

// Blocks generated in a shuffled order, in chunks of odd sizes, give the bits of
// one call.
TEST(NormalTest, CallOrderDoesNotMatter) {
  constexpr std::uint32_t kBlocks = 3000;
  const std::vector<float> fast_whole = Fast(kKey, kStream, 4 * kBlocks);
  const std::vector<double> precise_whole = Precise(kKey, kStream, 2 * kBlocks);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chunks;  // (first block, count)
  std::mt19937 rng(12345);  // only shuffles the order of the calls
  for (std::uint32_t b = 0; b < kBlocks;) {
    const std::uint32_t count =
        std::min(static_cast<std::uint32_t>(1 + rng() % 37), kBlocks - b);
    chunks.emplace_back(b, count);
    b += count;
  }
  std::shuffle(chunks.begin(), chunks.end(), rng);
  std::vector<float> fast(4 * kBlocks);
  std::vector<double> precise(2 * kBlocks);
  for (const auto& [first, count] : chunks) {
    FastNormals(kKey, kStream, first,
                std::span<float>(fast).subspan(4 * first, 4 * count));
    PreciseNormals(kKey, kStream, first,
                   std::span<double>(precise).subspan(2 * first, 2 * count));
  }
  EXPECT_TRUE(SameBits(fast, fast_whole));
  EXPECT_TRUE(SameBits(precise, precise_whole));
}

TEST(NormalTest, KeyMustFitIn32Bits) {
  EXPECT_NO_THROW(MakeRandomKey(0xFFFFFFFFu, 0xFFFFFFFFu));
  EXPECT_EQ(MakeRandomKey(5, 9).seed, 5u);
  EXPECT_EQ(MakeRandomKey(5, 9).trial, 9u);
  try {
    MakeRandomKey(std::uint64_t{1} << 32, 0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seed 4294967296"), std::string::npos)
        << e.what();
  }
  try {
    MakeRandomKey(0, std::uint64_t{1} << 40);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("trial 1099511627776"), std::string::npos)
        << e.what();
  }
}

TEST(NormalTest, CounterBlocksMustExist) {
  std::vector<float> four(4), five(5);
  EXPECT_NO_THROW(FastNormals(kKey, kStream, 0xFFFFFFFFu, four));
  EXPECT_THROW(FastNormals(kKey, kStream, 0xFFFFFFFFu, five), std::invalid_argument);
  std::vector<double> two(2), three(3);
  EXPECT_NO_THROW(PreciseNormals(kKey, kStream, 0xFFFFFFFFu, two));
  EXPECT_THROW(PreciseNormals(kKey, kStream, 0xFFFFFFFFu, three), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::sim
