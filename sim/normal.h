// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Counter-based standard normal variates. Every variate is a pure function of
// (key, stream, index): no generator state, so the numbers never depend on the
// thread that asks for them or on the order of the calls.
//
// Bits: Philox4x32-10 [Salmon2011] (the Random123 reference constants), a keyed
// bijection of a 128-bit counter onto four 32-bit words w0..w3:
//
//   key     = {seed, trial}                      2 x 32 bits, MakeRandomKey
//   counter = {block, position, sensor, tag}     4 x 32 bits, StreamId + block
//
// A stream is (key, StreamId); its variates are numbered from 0 and come in
// blocks of consecutive counter values. Both transforms are Box-Muller
// [BoxMuller1958]: for independent u in (0,1] and angle theta uniform on the circle,
//
//   z0 = sqrt(-2 ln u) cos(theta),  z1 = sqrt(-2 ln u) sin(theta)       (BM)
//
// are independent N(0, 1).
//
// Neither transform uses std::*_distribution or a shared engine.

#include <cstddef>
#include <cstdint>
#include <span>

namespace mpcal::sim {

// The Philox key of one Monte Carlo trial.
struct RandomKey {
  std::uint32_t seed = 0;
  std::uint32_t trial = 0;
};

// key = {seed, trial}. Both must fit in 32 bits (seeds and trial indices of a
// study do); throws std::invalid_argument naming the one that does not.
RandomKey MakeRandomKey(std::uint64_t seed, std::uint64_t trial);

// What a stream of variates is for: counter word 3. New noise processes (bias
// instability, rate random walk, turn-on bias) take new tags; existing tags never
// change meaning, so adding a process leaves the other streams' bits unchanged.
enum class StreamTag : std::uint32_t {
  kWhiteAggregate = 1,   // the three position-mean variates of aggregate mode
  kWhiteRaw = 2,         // the 3 N per-sample variates of raw mode
  kRandomPositions = 3,  // the directions of the random:N position sets
  // Time-correlated noise (sim/generator.h gives the variate layouts):
  kBiasInstabilityAggregate = 4,  // Gauss-Markov: entry and window variates, aggregate
  kBiasInstabilityRaw = 5,        // Gauss-Markov: entry and per-sample innovations, raw
  kRandomWalkAggregate = 6,       // rate random walk, aggregate
  kRandomWalkRaw = 7,             // rate random walk, raw
  kTurnOnBias = 8,                // the turn-on bias of each axis, both modes
  // The calibration rig (sim/rig.h gives the variate layouts):
  kPoseError = 9,       // the small rotation of each mount
  kTurntableRate = 10,  // the scatter of each visit's table rate
  kEarthHeading = 11,   // the heading of the horizontal Earth rate in each window
  // Synthetic logs (sim/log_generator.h gives the variate layouts):
  kLogTimestampJitter = 12,  // the jitter of each sample time
  kLogMotion = 13,           // each reorientation's wobble, twist and antipodal axis
  // A population of sensors (experiments/engine/population.h):
  kPopulationTruth = 14,  // the nine true parameters drawn for each trial
};

// Counter words 1..3 of a stream; word 0 is the block index.
struct StreamId {
  std::uint32_t position = 0;
  std::uint32_t sensor = 0;  // SensorKind
  StreamTag tag = StreamTag::kWhiteAggregate;
};

// Precise transform, for few variates (aggregate mode, random directions).
// Block b of the stream gives variates 2b and 2b+1 by (BM), in double, with
//
//   u     = (floor(W01 / 2^12) + 1/2) 2^-52,   W01 = w0 2^32 + w1
//   theta = 2 pi (floor(W23 / 2^12) + 1/2) 2^-52,   W23 = w2 2^32 + w3
//
// (odd multiples of 2^-53, exact in double, so u lies in the open (0,1): in
// [2^-53, 1 - 2^-53]) and std::log, std::sqrt, std::cos, std::sin.
// |z| <= sqrt(106 ln 2) = 8.57 and sqrt(-2 ln u) >= 1.49e-8 > 0: a pair is never
// (0, 0).
// out[i] = variate (2 first_block + i) of the stream. Throws std::invalid_argument
// if the blocks needed run past block 2^32 - 1.
void PreciseNormals(const RandomKey& key, const StreamId& stream,
                    std::uint32_t first_block, std::span<double> out);

// Fast transform, for many variates (raw mode). Block b gives variates 4b..4b+3:
// (z0, z1) from (w0, w1) and (z2, z3) from (w2, w3), each pair by (BM) in float
// with u = FastUniform(w_even), r = sqrt(-2 FastLog(u)), (sin, cos) =
// FastSinCos(w_odd) and z = r cos, r sin. IEEE float add, multiply and sqrt only
// (no FMA contraction), so the values are bitwise identical for every SimdLevel.
// Tails: u >= 2^-32, hence |z| <= sqrt(64 ln 2) = 6.66; the exact normal has
// P(|z| > 6.66) = 2.7e-11, mass that this transform lacks in its tails.
// Each variate is within 1.5e-7 (1 + |z|) of (BM) evaluated in double on the same
// u and theta (measured on 2^24 variates; the tests check 3e-7).
// out[i] = variate (4 first_block + i) of the stream. Cost: see
// sim/bench/normal_bench.cc (about 1 ns per variate with AVX-512), paid in
// whole groups of kFastNormalsGroup variates counted from first_block and, for the
// rest of the call, one group of the rest rounded up to a multiple of 64: a call for
// n costs n rounded up to a multiple of 64, so consecutive calls that each ask for
// a multiple of kFastNormalsGroup cost no more than one call for all.
// Throws std::invalid_argument if the blocks needed run past block 2^32 - 1.
void FastNormals(const RandomKey& key, const StreamId& stream, std::uint32_t first_block,
                 std::span<float> out);
inline constexpr std::size_t kFastNormalsGroup = 256;  // 64 blocks

// The instruction sets FastNormals is compiled for; it runs the best one the CPU
// and OS support. Exposed so that the tests can check that all give the same bits.
// kAvx2 and kAvx512 exist on x86 only: elsewhere, and in a build of sim/normal.cc
// with MPCAL_PORTABLE_NORMALS defined (which the tests use to check that the
// portable code gives the same bits), BestSimdLevel() is kBaseline.
enum class SimdLevel { kBaseline, kAvx2, kAvx512 };
SimdLevel BestSimdLevel();
// FastNormals at a given level; throws std::invalid_argument above BestSimdLevel().
void FastNormals(SimdLevel level, const RandomKey& key, const StreamId& stream,
                 std::uint32_t first_block, std::span<float> out);

// The pieces of the fast transform, exactly as FastNormals evaluates them.
//
// u = float(floor(w / 2)) + 1/2, rounded to float, times 2^-31: in [2^-32, 1].
float FastUniform(std::uint32_t w);

// Natural log for u in [2^-32, 1] (any positive normal float in fact):
//   u = 2^k m, m in [sqrt(1/2), sqrt(2)), x = m - 1,
//   ln u = k ln 2 + x - x^2/2 + x^3 P(x)
// with the degree-8 minimax P of Cephes logf [Moshier1989] and ln 2 split in two
// parts. Measured against double std::log over every float u in [2^-32, 1]:
//   |FastLog(u) - ln u| <= 8.1e-8 |ln u|   (so <= 9.8e-7 absolute), and
//   FastLog(u) <= 0, so sqrt(-2 FastLog(u)) is never NaN.
// The tests check 1e-7 |ln u| on a dense grid.
float FastLog(float u);

// sin and cos of theta(w) = 2 pi (floor(w / 64) + 1/2) 2^-26. The reduction is
// exact in integers: the top bits of w + 2^29 give the quadrant n, the rest
// phi = theta - n pi/2 in (-pi/4, pi/4); then the Cephes sinf/cosf minimax
// polynomials [Moshier1989] in phi and the quadrant's signs and swap.
// Measured against double std::sin/std::cos over all 2^26 angles: |error| <=
// 9.3e-8 for both. The tests check 1e-7 on a dense grid.
struct SinCos {
  float sin = 0.0f;
  float cos = 0.0f;
};
SinCos FastSinCos(std::uint32_t w);

}  // namespace mpcal::sim
