// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/design/order_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimators/base/number_text.h"

namespace mpcal::estimators {
namespace {

void Require(bool ok, const std::string& field, double value, const char* constraint) {
  if (!ok) {
    throw std::invalid_argument("order search: " + field + " = " + NumberText(value) +
                                " must be " + constraint);
  }
}

void Validate(int n, const OrderSearchOptions& o) {
  Require(n >= 1, "positions", n, ">= 1");
  Require(o.random_orders >= 0, "random_orders", o.random_orders, ">= 0");
  Require(o.max_passes >= 1, "max_passes", o.max_passes, ">= 1");
  Require(o.tolerance >= 0.0 && o.tolerance < 1.0, "tolerance", o.tolerance, "in [0, 1)");
}

// A uniform integer in [0, bound) by rejection of the engine's top range: no std
// distribution, whose output the standard leaves to the implementation.
int UniformBelow(std::mt19937_64& engine, int bound) {
  const auto b = static_cast<std::uint64_t>(bound);
  const std::uint64_t limit = std::mt19937_64::max() - std::mt19937_64::max() % b;
  std::uint64_t x = engine();
  while (x >= limit) x = engine();
  return static_cast<int>(x % b);
}

// f(order), counted, refused when not finite.
class Counted {
 public:
  explicit Counted(const OrderObjective& f) : f_(f) {}
  double operator()(std::span<const int> order) {
    ++evaluations_;
    const double value = f_(order);
    if (!std::isfinite(value)) {
      throw std::invalid_argument("order search: the objective returned " +
                                  NumberText(value) + ", not a finite number");
    }
    return value;
  }
  std::int64_t evaluations() const { return evaluations_; }

 private:
  const OrderObjective& f_;
  std::int64_t evaluations_ = 0;
};

// First-improvement pairwise swaps from `start` (order_search.h, "searched").
EvaluatedOrder SwapSearch(EvaluatedOrder best, Counted& f, const OrderSearchOptions& o,
                          int& passes, int& swaps) {
  std::vector<int>& p = best.order;
  const std::size_t n = p.size();
  for (passes = 1; passes <= o.max_passes; ++passes) {
    bool kept = false;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        std::swap(p[i], p[j]);
        const double value = f(p);
        if (value < best.value * (1.0 - o.tolerance)) {
          best.value = value;
          kept = true;
          ++swaps;
        } else {
          std::swap(p[i], p[j]);
        }
      }
    }
    if (!kept) break;
  }
  passes = std::min(passes, o.max_passes);
  return best;
}

}  // namespace

std::vector<std::vector<int>> RandomOrders(int n, int count, std::uint64_t seed) {
  Require(n >= 1, "positions", n, ">= 1");
  Require(count >= 0, "random_orders", count, ">= 0");
  std::mt19937_64 engine(seed);
  std::vector<std::vector<int>> orders;
  for (int k = 0; k < count; ++k) {
    std::vector<int> p(static_cast<std::size_t>(n));
    std::iota(p.begin(), p.end(), 0);
    for (int i = n - 1; i > 0; --i) {  // Algorithm P [Knuth1997, Sec. 3.4.2]
      std::swap(p[static_cast<std::size_t>(i)],
                p[static_cast<std::size_t>(UniformBelow(engine, i + 1))]);
    }
    orders.push_back(std::move(p));
  }
  return orders;
}

OrderSearchResult SearchOrder(int n, const OrderObjective& objective,
                              const OrderSearchOptions& options) {
  Validate(n, options);
  Counted f(objective);
  OrderSearchResult result;
  result.listed.order.resize(static_cast<std::size_t>(n));
  std::iota(result.listed.order.begin(), result.listed.order.end(), 0);
  result.listed.value = f(result.listed.order);
  for (std::vector<int>& p : RandomOrders(n, options.random_orders, options.seed)) {
    const double value = f(p);
    result.random.push_back({std::move(p), value});
  }
  result.searched = SwapSearch(result.listed, f, options, result.passes, result.swaps);
  result.evaluations = f.evaluations();
  return result;
}

}  // namespace mpcal::estimators
