// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/design/order_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace mpcal::estimators {
namespace {

std::vector<int> Identity(int n) {
  std::vector<int> p(static_cast<std::size_t>(n));
  std::iota(p.begin(), p.end(), 0);
  return p;
}

bool IsPermutation(std::vector<int> p) {
  std::sort(p.begin(), p.end());
  return p == Identity(static_cast<int>(p.size()));
}

// The least f over all n! orders.
double BruteForceMinimum(int n, const OrderObjective& f) {
  std::vector<int> p = Identity(n);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, f(p));
  } while (std::next_permutation(p.begin(), p.end()));
  return best;
}

// A quadratic assignment objective from fixed random matrices (seed 7): visiting
// position a at slot k costs A[a][k], and positions a, b at slots k, l cost
// B[a][b] W[k][l]. Its optimum is not reachable by swaps in general.
class QuadraticAssignment {
 public:
  explicit QuadraticAssignment(int n) : n_(n) {
    std::mt19937_64 engine(7);
    const auto draw = [&] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
    for (int i = 0; i < n * n; ++i) {
      a_.push_back(draw());
      b_.push_back(draw());
      w_.push_back(draw());
    }
  }
  double operator()(std::span<const int> p) const {
    double f = 0.0;
    for (int k = 0; k < n_; ++k) {
      f += a_[static_cast<std::size_t>(p[k] * n_ + k)];
      for (int l = 0; l < n_; ++l) {
        f += b_[static_cast<std::size_t>(p[k] * n_ + p[l])] *
             w_[static_cast<std::size_t>(k * n_ + l)];
      }
    }
    return f;
  }

 private:
  int n_;
  std::vector<double> a_, b_, w_;
};

TEST(OrderSearch, FindsTheOrderOfARearrangementObjectiveAsBruteForceDoes) {
  // f(p) = sum_k (p[k] - t[k])^2 for a target order t: every order other than t has
  // a pair out of t's order, whose swap lowers f by 2 (p_i - p_j)(t_j - t_i) > 0
  // (the rearrangement inequality), so swaps reach the unique minimum f(t) = 0.
  const std::vector<int> target = {3, 0, 4, 1, 2};
  const OrderObjective f = [&](std::span<const int> p) {
    double sum = 1.0;  // a positive floor, so that the relative tolerance applies
    for (std::size_t k = 0; k < p.size(); ++k) sum += std::pow(p[k] - target[k], 2);
    return sum;
  };
  const OrderSearchResult r = SearchOrder(5, f, {.random_orders = 0, .max_passes = 10});
  EXPECT_EQ(r.searched.order, target);
  EXPECT_EQ(r.searched.value, 1.0);
  EXPECT_EQ(BruteForceMinimum(5, f), 1.0);
  EXPECT_EQ(r.listed.order, Identity(5));
  EXPECT_EQ(r.listed.value, f(Identity(5)));
}

TEST(OrderSearch, EndsInALocalOptimumNoBetterThanTheGlobalOne) {
  constexpr int n = 6;
  const QuadraticAssignment qap(n);
  const OrderObjective f = [&](std::span<const int> p) { return qap(p); };
  const OrderSearchOptions options{.random_orders = 5, .max_passes = 50};
  const OrderSearchResult r = SearchOrder(n, f, options);
  ASSERT_TRUE(IsPermutation(r.searched.order));
  EXPECT_EQ(r.searched.value, f(r.searched.order));
  EXPECT_LE(r.searched.value, r.listed.value);
  EXPECT_GE(r.searched.value, BruteForceMinimum(n, f));
  ASSERT_LT(r.passes, options.max_passes);  // it ended because a pass kept nothing
  // No single swap of the result lowers f by more than the tolerance.
  std::vector<int> p = r.searched.order;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      std::swap(p[i], p[j]);
      EXPECT_GE(f(p), r.searched.value * (1.0 - options.tolerance)) << i << ", " << j;
      std::swap(p[i], p[j]);
    }
  }
}

TEST(OrderSearch, KeepsTheFirstImprovingSwapAndCountsPasses) {
  // Three positions, f by table; the search, by hand:
  //   pass 1 from 012 (10): swap 0,1 -> 102 (9) kept; swap 0,2 -> 201 (8) kept;
  //          swap 1,2 -> 210 (12) undone;
  //   pass 2 from 201 (8): 021 (11), 102 (9), 210 (12): none kept, so 2 passes.
  const std::map<std::vector<int>, double> table = {{{0, 1, 2}, 10}, {{1, 0, 2}, 9},
                                                    {{2, 0, 1}, 8},  {{2, 1, 0}, 12},
                                                    {{0, 2, 1}, 11}, {{1, 2, 0}, 7}};
  const OrderObjective f = [&](std::span<const int> p) {
    return table.at(std::vector<int>(p.begin(), p.end()));
  };
  const OrderSearchResult r = SearchOrder(3, f, {.random_orders = 0});
  EXPECT_EQ(r.searched.order, (std::vector<int>{2, 0, 1}));
  EXPECT_EQ(r.searched.value, 8);
  EXPECT_EQ(r.passes, 2);
  EXPECT_EQ(r.swaps, 2);
  EXPECT_EQ(r.evaluations, 1 + 3 + 3);
  // 120 (7) is better but two swaps from 201, each through a worse order: a local
  // optimum, as documented.
  EXPECT_EQ(BruteForceMinimum(3, f), 7);
}

TEST(OrderSearch, StopsAfterMaxPasses) {
  const std::vector<int> target = {4, 3, 2, 1, 0};
  const OrderObjective f = [&](std::span<const int> p) {
    double sum = 1.0;
    for (std::size_t k = 0; k < p.size(); ++k) sum += std::pow(p[k] - target[k], 2);
    return sum;
  };
  const OrderSearchResult r = SearchOrder(5, f, {.random_orders = 0, .max_passes = 1});
  EXPECT_EQ(r.passes, 1);
  EXPECT_EQ(r.evaluations, 1 + 10);  // the listed order, then the 10 swaps of 5
}

TEST(OrderSearch, KeepsNoSwapThatGainsLessThanTheTolerance) {
  // Swapping 0 and 1 lowers f by 1e-7 relative, less than the tolerance 1e-6.
  const OrderObjective f = [](std::span<const int> p) {
    return p[0] == 0 ? 1.0 : 1.0 - 1e-7;
  };
  const OrderSearchResult r = SearchOrder(2, f, {.random_orders = 0});
  EXPECT_EQ(r.searched.order, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.swaps, 0);
  EXPECT_EQ(r.passes, 1);
  const OrderSearchResult any = SearchOrder(2, f, {.random_orders = 0, .tolerance = 0.0});
  EXPECT_EQ(any.searched.order, (std::vector<int>{1, 0}));
}

TEST(OrderSearch, IsTheSameBitsEveryTime) {
  const QuadraticAssignment qap(7);
  const OrderObjective f = [&](std::span<const int> p) { return qap(p); };
  const OrderSearchResult a = SearchOrder(7, f);
  const OrderSearchResult b = SearchOrder(7, f);
  EXPECT_EQ(a.searched.order, b.searched.order);
  EXPECT_EQ(a.searched.value, b.searched.value);
  ASSERT_EQ(a.random.size(), 30u);
  for (std::size_t k = 0; k < a.random.size(); ++k) {
    EXPECT_EQ(a.random[k].order, b.random[k].order);
    EXPECT_EQ(a.random[k].value, b.random[k].value);
  }
  EXPECT_EQ(a.evaluations, b.evaluations);
}

TEST(RandomOrders, ArePermutationsFixedByTheSeed) {
  const auto a = RandomOrders(9, 20, 1);
  ASSERT_EQ(a.size(), 20u);
  for (const auto& p : a) EXPECT_TRUE(IsPermutation(p));
  EXPECT_EQ(a, RandomOrders(9, 20, 1));
  EXPECT_NE(a, RandomOrders(9, 20, 2));
  EXPECT_EQ(RandomOrders(1, 3, 1), (std::vector<std::vector<int>>(3, {0})));
  EXPECT_TRUE(RandomOrders(4, 0, 1).empty());
}

TEST(RandomOrders, AreUniform) {
  // 6000 orders of 3: each of the 6 should come 1000 times, with a binomial SD of
  // sqrt(6000 (1/6)(5/6)) = 28.9; 5 SD either side holds for any seed but once in
  // ~10^6 (the seed is fixed, not tuned).
  std::map<std::vector<int>, int> count;
  for (const auto& p : RandomOrders(3, 6000, 1)) ++count[p];
  ASSERT_EQ(count.size(), 6u);
  for (const auto& [p, c] : count) {
    EXPECT_NEAR(c, 1000, 5 * 28.9) << p[0] << p[1] << p[2];
  }
}

TEST(OrderSearch, RefusesBadArgumentsNamingThem) {
  const OrderObjective f = [](std::span<const int>) { return 1.0; };
  const auto message = [&](int n, OrderSearchOptions o) {
    try {
      SearchOrder(n, f, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(0, {}).find("positions = 0 must be >= 1"), std::string::npos);
  EXPECT_NE(message(3, {.random_orders = -1}).find("random_orders"), std::string::npos);
  EXPECT_NE(message(3, {.max_passes = 0}).find("max_passes"), std::string::npos);
  EXPECT_NE(message(3, {.tolerance = 1.0}).find("tolerance"), std::string::npos);
  EXPECT_NE(message(3, {.tolerance = -1e-3}).find("tolerance"), std::string::npos);
  const OrderObjective nan = [](std::span<const int>) {
    return std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_THROW(SearchOrder(3, nan), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::estimators
