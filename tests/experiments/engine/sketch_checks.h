// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the quantile sketch's tests share: a block's sketch, and the check that a
// sketch read back from another form (its parts, its bit runs) acts as the one it
// came from in everything a run does with it, to the bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "experiments/engine/quantile_sketch.h"

namespace mpcal::experiments {

// A block's sketch: `n` values |N(0, 1)|, binned from the start.
inline QuantileSketch BlockSketch(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z;  // test data only
  QuantileSketch q;
  q.StartBinned();
  for (int i = 0; i < n; ++i) q.Add(std::abs(z(rng)));
  return q;
}

// `read` (equal to `block`) merged into a dense `run` as `block` is, and its
// quantiles; then `read` merged into by the run, added to and merged into itself,
// each as `block` is.
inline void ExpectActsAsTheSketch(const QuantileSketch& read, const QuantileSketch& block,
                                  const QuantileSketch& run) {
  ASSERT_EQ(read, block);
  ASSERT_EQ(read.bins(), block.bins());
  QuantileSketch run_dense = run, run_read = run;
  run_dense.Merge(block);
  run_read.Merge(read);
  EXPECT_EQ(run_read, run_dense);
  EXPECT_EQ(run_read.bins(), run_dense.bins());
  for (const std::int64_t num : {0, 1, 500, 999, 1000}) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*read.Quantile(num, 1000)),
              std::bit_cast<std::uint64_t>(*block.Quantile(num, 1000)))
        << num;
  }
  QuantileSketch into = read, expected = block;
  into.Merge(run_dense);
  expected.Merge(run_dense);
  EXPECT_EQ(into, expected);
  into = read;
  expected = block;
  for (const double v : {0.0, 1e-3, 3e2}) {
    into.Add(v);
    expected.Add(v);
  }
  EXPECT_EQ(into, expected);
  into = read;
  expected = block;
  into.Merge(into);
  expected.Merge(expected);
  EXPECT_EQ(into, expected);
  EXPECT_EQ(into.count(), 2 * block.count());
}

}  // namespace mpcal::experiments
