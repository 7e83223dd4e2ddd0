// The trial loop's fits allocate nothing once a thread has fitted a design of that
// size: the Gauss-Helmert fit, diagonal and full weight. A binary of its own, since
// it counts every heap allocation of the process.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "estimators/gauss_helmert.h"
#include "tests/estimators/test_designs.h"

// Not inlined, so that GCC does not pair malloc with a delete-expression and warn
// (-Wmismatched-new-delete).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace mpcal::estimators::testing {
namespace {

// A correlated covariance of n positions (a random walk's min(i, j), a common
// term and a white diagonal).
PositionCovariance Correlated(int n) {
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      C(i, j) = 1e-9 * (std::min(i, j) + 1) + 4e-9 + (i == j ? 5e-9 : 0.0);
    }
  }
  return PositionCovariance(C);
}

TEST(FitAllocation, WarmFitsDoNotAllocate) {
  const PositionCovariance C = Correlated(26);
  std::vector<std::vector<StaticObservation>> trials;
  for (std::uint64_t t = 0; t < 5; ++t) trials.push_back(NoisyTable1Trial(3, t));
  for (const bool full : {false, true}) {
    const auto fit = [&](const std::vector<StaticObservation>& obs) {
      return full ? SolveGaussHelmertNorm(obs, kGravity, C)
                  : SolveGaussHelmertNorm(obs, kGravity);
    };
    const long cold = g_allocations.load();
    ASSERT_TRUE(fit(trials[0]).ok());  // warms the thread's positions
    const long before = g_allocations.load();
    EXPECT_GT(before, cold) << "the first fit sizes its arrays: the counter counts";
    for (std::size_t t = 1; t < trials.size(); ++t) {
      const Estimate e = fit(trials[t]);
      EXPECT_TRUE(e.ok()) << e.message;
      EXPECT_GE(e.iterations, 2);  // the fits took steps
    }
    EXPECT_EQ(g_allocations.load(), before) << (full ? "full" : "diagonal");
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
