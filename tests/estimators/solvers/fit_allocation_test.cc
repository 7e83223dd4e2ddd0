// SPDX-License-Identifier: BSD-3-Clause
// The trial loop's fits allocate nothing once a thread has fitted a design of that
// size: the Gauss-Helmert fit, diagonal and full weight; MSPM with the mounting
// rotation. A binary of its own, since it counts every heap allocation of the
// process.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <vector>

#include "estimators/solvers/gauss_helmert.h"
#include "estimators/solvers/known_orientation_lsq.h"
#include "tests/counting_allocator.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

// Checks the fits of `trials` (one design) after a first one: none allocates.
void ExpectWarmFitsDoNotAllocate(
    const std::vector<std::vector<StaticObservation>>& trials) {
  const PositionCovariance C = DriftLikeCovariance(static_cast<int>(trials[0].size()));
  for (const bool full : {false, true}) {
    const auto fit = [&](const std::vector<StaticObservation>& obs) {
      return full ? SolveGaussHelmertNorm(obs, kGravity, C)
                  : SolveGaussHelmertNorm(obs, kGravity);
    };
    const long cold = g_allocations.load();
    ASSERT_TRUE(fit(trials[0]).ok());  // warms the thread's positions
    const long before = g_allocations.load();
    long steps = 0;
    for (std::size_t t = 1; t < trials.size(); ++t) steps += fit(trials[t]).iterations;
    const long after = g_allocations.load();
    EXPECT_GT(before, cold) << "the first fit sizes its arrays: the counter counts";
    EXPECT_EQ(after, before) << (full ? "full" : "diagonal");
    EXPECT_GE(steps, 2 * static_cast<long>(trials.size() - 1));  // the fits took steps
  }
}

// Cube26 (Eigen's unblocked Cholesky, n < 32) and 60 positions (blocked), each a
// new size for the thread.
TEST(FitAllocation, WarmFitsDoNotAllocate) {
#if !defined(MPCAL_COUNTS_ALLOCATIONS)
  GTEST_SKIP() << "AddressSanitizer replaces the allocator";
#endif
  std::vector<std::vector<StaticObservation>> cube26, random60;
  for (std::uint64_t t = 0; t < 5; ++t) cube26.push_back(NoisyTable1Trial(3, t));
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    random60.push_back(NoiseFreeObservations(Table1Accelerometer(),
                                             RandomDirections(60, seed), kGravity));
  }
  ExpectWarmFitsDoNotAllocate(cube26);
  ExpectWarmFitsDoNotAllocate(random60);
}

// MSPM with the mounting rotation: fixed-size normal matrices (4 x 4, 12 x 12) and
// an Estimate of fixed-size members, so no fit allocates, the first one neither.
TEST(FitAllocation, MountedKnownOrientationFitsDoNotAllocate) {
#if !defined(MPCAL_COUNTS_ALLOCATIONS)
  GTEST_SKIP() << "AddressSanitizer replaces the allocator";
#endif
  std::vector<std::vector<StaticObservation>> trials;
  for (std::uint64_t t = 0; t < 5; ++t) trials.push_back(NoisyTable1Trial(3, t));
  const long before = g_allocations.load();
  int converged = 0;
  for (const std::vector<StaticObservation>& obs : trials) {
    converged += SolveMountedKnownOrientationLsq(obs, kGravity).mounting.has_value();
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_EQ(converged, 5);
}

}  // namespace
}  // namespace mpcal::estimators::testing
