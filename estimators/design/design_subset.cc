// SPDX-License-Identifier: BSD-3-Clause
// SelectDesignSubset of design_search.h: the best N-subset of reachable orientations
// by greedy forward selection and Fedorov exchange [Fedorov1972].
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "estimators/design/design_search.h"
#include "estimators/internal/design_objective.h"

namespace mpcal::estimators {
namespace {

using design_internal::Cap;
using design_internal::Objective;
using design_internal::Require;
using design_internal::RequireUnit;
using design_internal::TermModel;
using design_internal::Uniform;

// The candidates in the cap, after checking that each is a finite unit vector.
std::vector<int> Reachable(const std::vector<Eigen::Vector3d>& candidates,
                           const Cap& cap) {
  std::vector<int> reachable;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    RequireUnit(candidates[i], "candidates[" + std::to_string(i) + "]");
    if (cap.Contains(candidates[i])) reachable.push_back(static_cast<int>(i));
  }
  return reachable;
}

struct Subset {
  std::vector<int> members;  // candidate indices
  double phi = 0.0;
  int swaps = 0;
};

ParamMatrix SumOf(const std::vector<int>& members,
                  const std::vector<ParamMatrix>& terms) {
  ParamMatrix J = ParamMatrix::Zero();
  for (const int m : members) J += terms[m];
  return J;
}

// Greedy forward selection: add, one at a time, the candidate that lowers phi most.
std::vector<int> GreedySubset(int count, const std::vector<int>& reachable,
                              const std::vector<ParamMatrix>& terms,
                              const Objective& objective) {
  std::vector<int> members;
  std::vector<char> used(terms.size(), 0);
  ParamMatrix J = ParamMatrix::Zero();
  while (static_cast<int>(members.size()) < count) {
    int best = -1;
    double best_phi = std::numeric_limits<double>::infinity();
    for (const int j : reachable) {
      if (used[j]) continue;
      const double phi = objective.Value(J + terms[j]);
      if (phi < best_phi) std::tie(best, best_phi) = std::pair(j, phi);
    }
    members.push_back(best);
    used[best] = 1;
    J += terms[best];
  }
  return members;
}

// `count` distinct reachable candidates by a partial Fisher-Yates shuffle.
std::vector<int> RandomSubset(int count, std::vector<int> reachable,
                              std::mt19937_64& engine) {
  for (int k = 0; k < count; ++k) {
    const auto left = static_cast<double>(reachable.size() - k);
    const int pick = k + static_cast<int>(Uniform(engine) * left);
    std::swap(reachable[k], reachable[pick]);
  }
  return {reachable.begin(), reachable.begin() + count};
}

// Fedorov exchange [Fedorov1972]: per pass, the swap of a member for a
// non-member that lowers phi most, applied while it lowers phi by >= tolerance.
Subset Exchange(std::vector<int> members, const std::vector<int>& reachable,
                const std::vector<ParamMatrix>& terms, const Objective& objective,
                const DesignSearchOptions& options) {
  Subset s{std::move(members), 0.0, 0};
  s.phi = objective.Value(SumOf(s.members, terms));
  while (s.swaps < options.max_iterations) {
    std::vector<char> in_set(terms.size(), 0);
    for (const int m : s.members) in_set[m] = 1;
    const ParamMatrix J = SumOf(s.members, terms);
    std::size_t out = 0;
    int in = -1;
    double best_phi = s.phi - options.tolerance;
    for (std::size_t a = 0; a < s.members.size(); ++a) {
      for (const int j : reachable) {
        if (in_set[j]) continue;
        const double phi = objective.Value(J - terms[s.members[a]] + terms[j]);
        if (phi < best_phi) std::tie(out, in, best_phi) = std::tuple(a, j, phi);
      }
    }
    if (in < 0) break;
    s.members[out] = in;
    s.phi = objective.Value(SumOf(s.members, terms));
    ++s.swaps;
  }
  return s;
}

}  // namespace

DesignSearchResult SelectDesignSubset(const DesignProblem& problem,
                                      const std::vector<Eigen::Vector3d>& candidates,
                                      const DesignSearchOptions& options) {
  design_internal::Validate(problem, options);
  const std::vector<int> reachable = Reachable(candidates, Cap(problem.max_tilt_deg));
  Require(problem.count <= static_cast<int>(reachable.size()), "DesignProblem.count",
          problem.count, "<= the number of reachable candidates");
  TermModel term(problem);
  std::vector<ParamMatrix> terms(candidates.size(), ParamMatrix::Zero());
  for (const int j : reachable) terms[j] = term(candidates[j]);
  // Ridge of the information of `count` average reachable candidates.
  const double share = problem.count / static_cast<double>(reachable.size());
  const Objective objective(problem.criterion,
                            design_internal::RidgeOf(SumOf(reachable, terms)) * share);
  std::mt19937_64 engine(options.seed);
  Subset best;
  int best_start = 0, iterations = 0;
  for (int start = 0; start < options.starts; ++start) {
    std::vector<int> initial =
        start == 0 ? GreedySubset(problem.count, reachable, terms, objective)
                   : RandomSubset(problem.count, reachable, engine);
    Subset s = Exchange(std::move(initial), reachable, terms, objective, options);
    iterations += s.swaps;
    if (start == 0 || s.phi < best.phi) std::tie(best, best_start) = std::pair(s, start);
  }
  std::sort(best.members.begin(), best.members.end());
  std::vector<Eigen::Vector3d> directions;
  for (const int m : best.members) directions.push_back(candidates[m]);
  DesignSearchResult result = design_internal::Finish(
      problem, std::move(directions), best_start, iterations, objective.evaluations());
  result.indices = best.members;
  return result;
}

}  // namespace mpcal::estimators
