// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The order in which a design visits its positions, where the order matters. Under
// white noise it does not (the information is a sum over the positions, crlb.h);
// under drift the positions' means are correlated in time (position_covariance.h:
// C_ij falls with the time between visits i and j), so the same directions visited
// in another order give another bound. Beside the design searches of
// design_search.h, which choose the directions, this chooses their order.
//
// A search over the orders (permutations) p of 0 .. n-1 for a small value of an
// objective f(p), which the caller gives (e.g. the full-noise bound of a study's
// sensors, studies/study_order.h); p[k] is the position visited k-th:
//   listed    p = (0, 1, .., n-1), the order given;
//   random    `random_orders` uniform permutations, each by a Fisher-Yates shuffle
//             [Knuth1997, Sec. 3.4.2, Algorithm P] from std::mt19937_64(seed) (its
//             output is fixed by the standard; no std distribution is used), for the
//             spread of f over orders;
//   searched  first-improvement pairwise swaps from the listed order: for i < j in
//             lexicographic order, swap p[i] and p[j] and keep the swap when
//               f(p) < f_best (1 - tolerance)
//             (f_best then f(p)), else undo it; pass after pass, until a pass keeps
//             no swap or `max_passes` passes are done.
// The swaps end in a local optimum of the swap neighbourhood (exact search is over
// n! orders); f_searched <= f_listed always. Single-threaded and deterministic: the
// same inputs give the same bits.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace mpcal::estimators {

struct OrderSearchOptions {
  int random_orders = 30;  // >= 0
  std::uint64_t seed = 1;  // of the random orders
  int max_passes = 3;      // >= 1
  // In [0, 1): the relative decrease a swap must bring to be kept. f is a bound,
  // resolved to far fewer digits than 1e-6 by anything that uses it.
  double tolerance = 1e-6;
};

// f(p) of an order p (a permutation of 0 .. n-1). It must return a finite value.
using OrderObjective = std::function<double(std::span<const int> order)>;

struct EvaluatedOrder {
  std::vector<int> order;
  double value = 0.0;
};

struct OrderSearchResult {
  EvaluatedOrder listed;
  std::vector<EvaluatedOrder> random;  // in the order drawn
  EvaluatedOrder searched;
  int passes = 0;                // the swap passes done, the last one included
  int swaps = 0;                 // the swaps kept
  std::int64_t evaluations = 0;  // calls of f, over all three
};

// The listed order, the random orders and the searched order of n positions. Throws
// std::invalid_argument naming the field for n < 1, bad options, or an objective that
// returns a value that is not finite.
OrderSearchResult SearchOrder(int n, const OrderObjective& objective,
                              const OrderSearchOptions& options = {});

// The random orders SearchOrder evaluates: `count` uniform permutations of 0 .. n-1,
// drawn one after the other from one std::mt19937_64(seed).
std::vector<std::vector<int>> RandomOrders(int n, int count, std::uint64_t seed);

}  // namespace mpcal::estimators
