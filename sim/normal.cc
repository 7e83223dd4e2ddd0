// SPDX-License-Identifier: BSD-3-Clause
#include "sim/normal.h"

// This file is compiled with -ffp-contract=off (no FMA contraction, so every SIMD
// level rounds the same float operations the same way) and -fno-math-errno (lets
// sqrt vectorise; it changes no value). See sim/CMakeLists.txt.
//
// On x86 the lane loops also exist as AVX2 and AVX-512 versions, chosen at run time
// (BestSimdLevel). Elsewhere, or with MPCAL_PORTABLE_NORMALS defined, only the
// portable baseline loop is compiled and BestSimdLevel() is kBaseline: the same bits
// (tests/sim/CMakeLists.txt builds this file so and compares its output with the
// library's).
#if (defined(__x86_64__) || defined(__i386__)) && !defined(MPCAL_PORTABLE_NORMALS)
#define MPCAL_NORMALS_X86 1
#else
#define MPCAL_NORMALS_X86 0
#endif

#include <Random123/philox.h>
#if MPCAL_NORMALS_X86
#include <immintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mpcal::sim {
namespace {

// Philox4x32 constants [Salmon2011], as in Random123's philox.h.
constexpr std::uint32_t kPhiloxM0 = 0xD2511F53u;
constexpr std::uint32_t kPhiloxM1 = 0xCD9E8D57u;
constexpr std::uint32_t kPhiloxW0 = 0x9E3779B9u;
constexpr std::uint32_t kPhiloxW1 = 0xBB67AE85u;
constexpr int kPhiloxRounds = 10;

constexpr std::uint64_t kMaxBlock = 0xFFFFFFFFu;

// Throws unless blocks [first_block, first_block + ceil(n / per_block)) all exist.
void CheckBlockRange(const char* function, std::uint32_t first_block, std::size_t n,
                     std::size_t per_block) {
  if (n == 0) return;
  const std::uint64_t last = first_block + (n - 1) / per_block;
  if (last > kMaxBlock) {
    throw std::invalid_argument(std::string(function) + ": " + std::to_string(n) +
                                " variates from block " + std::to_string(first_block) +
                                " need block " + std::to_string(last) +
                                ", past the last counter block 4294967295");
  }
}

// ---- Precise transform ---------------------------------------------------------

// (floor(W / 2^12) + 1/2) 2^-52 for W = hi 2^32 + lo: an odd multiple of 2^-53,
// exact in double, in [2^-53, 1 - 2^-53]. (With W / 2^11 and 2^-53, k + 1/2 would
// round to 2^53 at the top and give u = 1.)
double OpenUniform53(std::uint32_t hi, std::uint32_t lo) {
  const std::uint64_t w = (std::uint64_t{hi} << 32) | lo;
  return (static_cast<double>(w >> 12) + 0.5) * 0x1p-52;
}

// ---- Fast transform: scalar pieces, inlined into the lane loops ----------------

[[gnu::always_inline]] inline float FastUniformImpl(std::uint32_t w) {
  const auto k = static_cast<std::int32_t>(w >> 1);
  return (static_cast<float>(k) + 0.5f) * 0x1p-31f;
}

// Cephes logf [Moshier1989]: u = 2^k m, m in [sqrt(1/2), sqrt(2)), x = m - 1,
// ln u = x - x^2/2 + x^3 P(x) + k (0.693359375 - 2.12194440e-4).
[[gnu::always_inline]] inline float FastLogImpl(float u) {
  constexpr std::uint32_t kSqrtHalfBits = 0x3F3504F3u;  // bits of sqrt(1/2)
  const std::uint32_t offset = std::bit_cast<std::uint32_t>(u) - kSqrtHalfBits;
  const std::int32_t k = static_cast<std::int32_t>(offset) >> 23;
  const float m = std::bit_cast<float>((offset & 0x007FFFFFu) + kSqrtHalfBits);
  const float x = m - 1.0f;  // exact (Sterbenz)
  const float z = x * x;
  float p = 7.0376836292e-2f;
  p = p * x - 1.1514610310e-1f;
  p = p * x + 1.1676998740e-1f;
  p = p * x - 1.2420140846e-1f;
  p = p * x + 1.4249322787e-1f;
  p = p * x - 1.6668057665e-1f;
  p = p * x + 2.0000714765e-1f;
  p = p * x - 2.4999993993e-1f;
  p = p * x + 3.3333331174e-1f;
  const float fk = static_cast<float>(k);
  float y = p * x * z;
  y = y + -2.12194440e-4f * fk;
  y = y + -0.5f * z;
  return (x + y) + 0.693359375f * fk;
}

// Exact integer reduction of theta(w) = 2 pi ((w >> 6) + 1/2) 2^-26 to the
// quadrant n and phi = (pi/2) (2 r + 1) 2^-25 in (-pi/4, pi/4), then the Cephes
// sinf/cosf polynomials [Moshier1989] and the quadrant's swap and signs.
[[gnu::always_inline]] inline SinCos FastSinCosImpl(std::uint32_t w) {
  const std::uint32_t s = w + (1u << 29);
  const std::uint32_t n = s >> 30;
  const auto r = static_cast<std::int32_t>((s >> 6) & 0x00FFFFFFu) - (1 << 23);
  const float phi = static_cast<float>(2 * r + 1) *
                    static_cast<float>(std::numbers::pi / 2.0 * 0x1p-25);
  const float z = phi * phi;
  float sin_phi = -1.9515295891e-4f;
  sin_phi = sin_phi * z + 8.3321608736e-3f;
  sin_phi = sin_phi * z - 1.6666654611e-1f;
  sin_phi = sin_phi * z * phi + phi;
  float cos_phi = 2.443315711809948e-5f;
  cos_phi = cos_phi * z - 1.388731625493765e-3f;
  cos_phi = cos_phi * z + 4.166664568298827e-2f;
  cos_phi = cos_phi * z * z - 0.5f * z + 1.0f;
  // (sin, cos)(n pi/2 + phi) = (s, c), (c, -s), (-s, -c), (-c, s) for n = 0..3.
  const bool swap = (n & 1u) != 0;
  const float sin_abs = swap ? cos_phi : sin_phi;
  const float cos_abs = swap ? sin_phi : cos_phi;
  return SinCos{(n & 2u) != 0 ? -sin_abs : sin_abs,
                ((n + 1u) & 2u) != 0 ? -cos_abs : cos_abs};
}

// ---- Fast transform: lane loops ------------------------------------------------

// Blocks per group: 64 counters, 256 variates; four 512-bit vectors per word, so
// that the Philox rounds and the polynomial chains of the transform have enough
// independent work to hide their latencies. The last part of a call that is not a
// whole group takes one group of as many 16-lane steps (one 512-bit vector per
// word) as it needs: a call for the 78 variates of a trial's aggregate means draws
// 128 in one group of two vectors per word, whose chains overlap, where two groups
// of one vector had run one after the other. A lane's variates are the same bits
// in a group of any size (no operation mixes lanes).
constexpr int kLanes = 64;
constexpr int kTailLanes = 16;
constexpr std::size_t kGroupVariates = 4 * kLanes;
constexpr std::size_t kTailVariates = 4 * kTailLanes;
static_assert(kGroupVariates == kFastNormalsGroup, "the group normal.h documents");

// The four Philox words of Lanes counters, word-major (structure of arrays).
template <int Lanes>
struct LaneWords {
  static_assert(Lanes % 16 == 0, "whole 512-bit vectors per word");
  alignas(64) std::uint32_t w[4][Lanes];
};

// Philox4x32-10 [Salmon2011] in place on every lane of c, one round:
//   (hi0, lo0) = M0 c0,  (hi1, lo1) = M1 c2   (32 x 32 -> 64-bit products)
//   c = (hi1 ^ c1 ^ k0, lo1, hi0 ^ c3 ^ k1, lo0);  k += (W0, W1)
// Three versions with the same integer results (the two with intrinsics on x86
// only). Written as a plain lane loop,
// GCC 12 vectorises the product at AVX-512 only as an emulated 64 x 64 multiply
// (three vpmuludq and shuffles per 8 lanes): 2.8 ns per variate overall against
// 1.3 ns with the even/odd vpmuludq intrinsics below. So the AVX2 and AVX-512
// versions use intrinsics; the rest of the transform is auto-vectorised loops.
template <int Lanes>
void PhiloxLanesBaseline(const RandomKey& key, LaneWords<Lanes>& c) {
  for (int l = 0; l < Lanes; ++l) {
    std::uint32_t k0 = key.seed;
    std::uint32_t k1 = key.trial;
    for (int round = 0; round < kPhiloxRounds; ++round) {
      const std::uint64_t p0 = std::uint64_t{kPhiloxM0} * c.w[0][l];
      const std::uint64_t p1 = std::uint64_t{kPhiloxM1} * c.w[2][l];
      c.w[0][l] = static_cast<std::uint32_t>(p1 >> 32) ^ c.w[1][l] ^ k0;
      c.w[1][l] = static_cast<std::uint32_t>(p1);
      c.w[2][l] = static_cast<std::uint32_t>(p0 >> 32) ^ c.w[3][l] ^ k1;
      c.w[3][l] = static_cast<std::uint32_t>(p0);
      k0 += kPhiloxW0;
      k1 += kPhiloxW1;
    }
  }
}

#if MPCAL_NORMALS_X86
// High and low halves of a * m per 32-bit lane (m splat): the even lanes' and
// the odd lanes' 64-bit products, re-interleaved.
[[gnu::target("avx2"), gnu::always_inline]] inline void MulHiLo(__m256i a, __m256i m,
                                                                __m256i& hi,
                                                                __m256i& lo) {
  const __m256i even = _mm256_mul_epu32(a, m);
  const __m256i odd = _mm256_mul_epu32(_mm256_srli_epi64(a, 32), m);
  hi = _mm256_blend_epi32(_mm256_srli_epi64(even, 32), odd, 0xAA);
  lo = _mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xAA);
}

[[gnu::target("avx512f"), gnu::always_inline]] inline void MulHiLo(__m512i a, __m512i m,
                                                                   __m512i& hi,
                                                                   __m512i& lo) {
  // The maskz forms with a full mask are the plain instructions; unlike the
  // unmasked intrinsics they do not trip GCC 12's -Wuninitialized in its header.
  constexpr __mmask8 kAll = 0xFF;
  const __m512i even = _mm512_maskz_mul_epu32(kAll, a, m);
  const __m512i odd =
      _mm512_maskz_mul_epu32(kAll, _mm512_maskz_srli_epi64(kAll, a, 32), m);
  hi = _mm512_mask_blend_epi32(0xAAAA, _mm512_maskz_srli_epi64(kAll, even, 32), odd);
  lo = _mm512_mask_blend_epi32(0xAAAA, even, _mm512_maskz_slli_epi64(kAll, odd, 32));
}

// 16 lanes at a time: two 8-lane vectors per word, so that the state (8 ymm) and
// the temporaries fit in the 16 ymm registers.
template <int Lanes>
[[gnu::target("avx2")]] void PhiloxLanesAvx2(const RandomKey& key, LaneWords<Lanes>& c) {
  constexpr int kWidth = 8;
  constexpr int kVectors = 2;
  const __m256i m0 = _mm256_set1_epi32(static_cast<int>(kPhiloxM0));
  const __m256i m1 = _mm256_set1_epi32(static_cast<int>(kPhiloxM1));
  for (int first = 0; first < Lanes; first += kWidth * kVectors) {
    __m256i x[4][kVectors];
    for (int k = 0; k < 4; ++k) {
      for (int v = 0; v < kVectors; ++v) {
        x[k][v] = _mm256_load_si256(
            reinterpret_cast<const __m256i*>(c.w[k] + first + v * kWidth));
      }
    }
    std::uint32_t k0 = key.seed;
    std::uint32_t k1 = key.trial;
    for (int round = 0; round < kPhiloxRounds; ++round) {
      const __m256i key0 = _mm256_set1_epi32(static_cast<int>(k0));
      const __m256i key1 = _mm256_set1_epi32(static_cast<int>(k1));
      for (int v = 0; v < kVectors; ++v) {
        __m256i hi0, lo0, hi1, lo1;
        MulHiLo(x[0][v], m0, hi0, lo0);
        MulHiLo(x[2][v], m1, hi1, lo1);
        x[0][v] = _mm256_xor_si256(_mm256_xor_si256(hi1, x[1][v]), key0);
        x[1][v] = lo1;
        x[2][v] = _mm256_xor_si256(_mm256_xor_si256(hi0, x[3][v]), key1);
        x[3][v] = lo0;
      }
      k0 += kPhiloxW0;
      k1 += kPhiloxW1;
    }
    for (int k = 0; k < 4; ++k) {
      for (int v = 0; v < kVectors; ++v) {
        _mm256_store_si256(reinterpret_cast<__m256i*>(c.w[k] + first + v * kWidth),
                           x[k][v]);
      }
    }
  }
}

// All lanes at once: Lanes / 16 vectors of 16 lanes per word.
template <int Lanes>
[[gnu::target("avx512f")]] void PhiloxLanesAvx512(const RandomKey& key,
                                                  LaneWords<Lanes>& c) {
  constexpr int kWidth = 16;
  constexpr int kVectors = Lanes / kWidth;
  const __m512i m0 = _mm512_set1_epi32(static_cast<int>(kPhiloxM0));
  const __m512i m1 = _mm512_set1_epi32(static_cast<int>(kPhiloxM1));
  __m512i x[4][kVectors];
  for (int k = 0; k < 4; ++k) {
    for (int v = 0; v < kVectors; ++v) x[k][v] = _mm512_load_si512(c.w[k] + v * kWidth);
  }
  std::uint32_t k0 = key.seed;
  std::uint32_t k1 = key.trial;
  for (int round = 0; round < kPhiloxRounds; ++round) {
    const __m512i key0 = _mm512_set1_epi32(static_cast<int>(k0));
    const __m512i key1 = _mm512_set1_epi32(static_cast<int>(k1));
    for (int v = 0; v < kVectors; ++v) {
      __m512i hi0, lo0, hi1, lo1;
      MulHiLo(x[0][v], m0, hi0, lo0);
      MulHiLo(x[2][v], m1, hi1, lo1);
      x[0][v] = _mm512_xor_si512(_mm512_xor_si512(hi1, x[1][v]), key0);
      x[1][v] = lo1;
      x[2][v] = _mm512_xor_si512(_mm512_xor_si512(hi0, x[3][v]), key1);
      x[3][v] = lo0;
    }
    k0 += kPhiloxW0;
    k1 += kPhiloxW1;
  }
  for (int k = 0; k < 4; ++k) {
    for (int v = 0; v < kVectors; ++v) _mm512_store_si512(c.w[k] + v * kWidth, x[k][v]);
  }
}

#endif  // MPCAL_NORMALS_X86

template <int Lanes>
using PhiloxLanesFunction = void (*)(const RandomKey&, LaneWords<Lanes>&);

// Variates 4 block0 .. 4 (block0 + Lanes) - 1 of the stream into dst: (BM) on
// the lanes of c, then interleaved so that block b's four variates are adjacent.
template <int Lanes, PhiloxLanesFunction<Lanes> kPhilox>
[[gnu::always_inline]] inline void GroupNormals(const RandomKey& key,
                                                const StreamId& stream,
                                                std::uint32_t block0, float* dst) {
  LaneWords<Lanes> c;
  for (int l = 0; l < Lanes; ++l) {
    c.w[0][l] = block0 + static_cast<std::uint32_t>(l);
    c.w[1][l] = stream.position;
    c.w[2][l] = stream.sensor;
    c.w[3][l] = static_cast<std::uint32_t>(stream.tag);
  }
  kPhilox(key, c);
  alignas(64) float z[4][Lanes];
  for (int l = 0; l < Lanes; ++l) {
    for (int pair = 0; pair < 2; ++pair) {
      const float u = FastUniformImpl(c.w[2 * pair][l]);
      const float r = std::sqrt(-2.0f * FastLogImpl(u));  // (BM)
      const SinCos sc = FastSinCosImpl(c.w[2 * pair + 1][l]);
      z[2 * pair][l] = r * sc.cos;
      z[2 * pair + 1][l] = r * sc.sin;
    }
  }
  for (int l = 0; l < Lanes; ++l) {
    for (int k = 0; k < 4; ++k) dst[4 * l + k] = z[k][l];
  }
}

// The last n <= 4 Lanes variates of a call, from block `block` on, in one group of
// Lanes: through a buffer unless the group is whole.
template <int Lanes, typename Philox>
[[gnu::always_inline]] inline void RestNormals(const RandomKey& key,
                                               const StreamId& stream,
                                               std::uint32_t block, float* out,
                                               std::size_t n) {
  constexpr PhiloxLanesFunction<Lanes> kPhilox = Philox::template kRounds<Lanes>;
  if (n == 4 * Lanes) {
    GroupNormals<Lanes, kPhilox>(key, stream, block, out);
    return;
  }
  alignas(64) float rest[4 * Lanes];
  GroupNormals<Lanes, kPhilox>(key, stream, block, rest);
  std::copy_n(rest, n, out);
}

// Whole groups of kLanes, then the rest in one group of 16, 32, 48 or 64 lanes.
// Philox::kRounds<Lanes>: the Philox rounds of one instruction set.
template <typename Philox>
[[gnu::always_inline]] inline void FillNormals(const RandomKey& key,
                                               const StreamId& stream,
                                               std::uint32_t first_block, float* out,
                                               std::size_t n) {
  std::size_t i = 0;
  std::uint32_t block = first_block;
  for (; i + kGroupVariates <= n; i += kGroupVariates, block += kLanes) {
    GroupNormals<kLanes, Philox::template kRounds<kLanes>>(key, stream, block, out + i);
  }
  const std::size_t rest = n - i;
  switch ((rest + kTailVariates - 1) / kTailVariates) {
    case 0:
      return;
    case 1:
      return RestNormals<kTailLanes, Philox>(key, stream, block, out + i, rest);
    case 2:
      return RestNormals<2 * kTailLanes, Philox>(key, stream, block, out + i, rest);
    case 3:
      return RestNormals<3 * kTailLanes, Philox>(key, stream, block, out + i, rest);
    default:
      return RestNormals<kLanes, Philox>(key, stream, block, out + i, rest);
  }
}
static_assert(kLanes == 4 * kTailLanes, "FillNormals: the rest in one to four steps");

using FillFunction = void (*)(const RandomKey&, const StreamId&, std::uint32_t, float*,
                              std::size_t);

// The same loops compiled for three instruction sets (GCC inlines the baseline
// helpers into each target and vectorises them there).
#if MPCAL_NORMALS_X86
struct PhiloxAvx512 {
  template <int Lanes>
  static constexpr PhiloxLanesFunction<Lanes> kRounds = PhiloxLanesAvx512<Lanes>;
};
struct PhiloxAvx2 {
  template <int Lanes>
  static constexpr PhiloxLanesFunction<Lanes> kRounds = PhiloxLanesAvx2<Lanes>;
};
[[gnu::target("avx512f")]] void FillAvx512(const RandomKey& key, const StreamId& stream,
                                           std::uint32_t first_block, float* out,
                                           std::size_t n) {
  FillNormals<PhiloxAvx512>(key, stream, first_block, out, n);
}
[[gnu::target("avx2")]] void FillAvx2(const RandomKey& key, const StreamId& stream,
                                      std::uint32_t first_block, float* out,
                                      std::size_t n) {
  FillNormals<PhiloxAvx2>(key, stream, first_block, out, n);
}
#endif  // MPCAL_NORMALS_X86
struct PhiloxBaseline {
  template <int Lanes>
  static constexpr PhiloxLanesFunction<Lanes> kRounds = PhiloxLanesBaseline<Lanes>;
};
void FillBaseline(const RandomKey& key, const StreamId& stream, std::uint32_t first_block,
                  float* out, std::size_t n) {
  FillNormals<PhiloxBaseline>(key, stream, first_block, out, n);
}

SimdLevel DetectSimdLevel() {
#if MPCAL_NORMALS_X86
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return SimdLevel::kAvx512;
  if (__builtin_cpu_supports("avx2")) return SimdLevel::kAvx2;
#endif
  return SimdLevel::kBaseline;
}

// Never above BestSimdLevel() (FastNormals checks), so kBaseline in a portable build.
FillFunction FillFor([[maybe_unused]] SimdLevel level) {
#if MPCAL_NORMALS_X86
  switch (level) {
    case SimdLevel::kAvx512:
      return FillAvx512;
    case SimdLevel::kAvx2:
      return FillAvx2;
    case SimdLevel::kBaseline:
      break;
  }
#endif
  return FillBaseline;
}

}  // namespace

RandomKey MakeRandomKey(std::uint64_t seed, std::uint64_t trial) {
  const auto check = [](const char* name, std::uint64_t value) {
    if (value > 0xFFFFFFFFu) {
      throw std::invalid_argument(std::string("MakeRandomKey: ") + name + " " +
                                  std::to_string(value) +
                                  " does not fit in 32 bits (must be <= 4294967295)");
    }
    return static_cast<std::uint32_t>(value);
  };
  return RandomKey{check("seed", seed), check("trial", trial)};
}

void PreciseNormals(const RandomKey& key, const StreamId& stream,
                    std::uint32_t first_block, std::span<double> out) {
  CheckBlockRange("PreciseNormals", first_block, out.size(), 2);
  const r123::Philox4x32 philox;
  const r123::Philox4x32::key_type k = {{key.seed, key.trial}};
  for (std::size_t i = 0; i < out.size(); i += 2) {
    const r123::Philox4x32::ctr_type c = {
        {first_block + static_cast<std::uint32_t>(i / 2), stream.position, stream.sensor,
         static_cast<std::uint32_t>(stream.tag)}};
    const r123::Philox4x32::ctr_type w = philox(c, k);
    const double u = OpenUniform53(w[0], w[1]);
    const double theta = 2.0 * std::numbers::pi * OpenUniform53(w[2], w[3]);
    const double r = std::sqrt(-2.0 * std::log(u));  // (BM)
    out[i] = r * std::cos(theta);
    if (i + 1 < out.size()) out[i + 1] = r * std::sin(theta);
  }
}

SimdLevel BestSimdLevel() {
  static const SimdLevel level = DetectSimdLevel();
  return level;
}

void FastNormals(const RandomKey& key, const StreamId& stream, std::uint32_t first_block,
                 std::span<float> out) {
  FastNormals(BestSimdLevel(), key, stream, first_block, out);
}

void FastNormals(SimdLevel level, const RandomKey& key, const StreamId& stream,
                 std::uint32_t first_block, std::span<float> out) {
  if (static_cast<int>(level) > static_cast<int>(BestSimdLevel())) {
    throw std::invalid_argument("FastNormals: SIMD level " +
                                std::to_string(static_cast<int>(level)) +
                                " is not supported by this CPU (best is " +
                                std::to_string(static_cast<int>(BestSimdLevel())) + ")");
  }
  CheckBlockRange("FastNormals", first_block, out.size(), 4);
  FillFor(level)(key, stream, first_block, out.data(), out.size());
}

float FastUniform(std::uint32_t w) { return FastUniformImpl(w); }
float FastLog(float u) { return FastLogImpl(u); }
SinCos FastSinCos(std::uint32_t w) { return FastSinCosImpl(w); }

}  // namespace mpcal::sim
