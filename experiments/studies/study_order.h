// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal order`: the order of a study's positions under its whole noise model, and the
// number of positions and their dwell at the study's total time, from the bound alone
// (no simulation). Under drift the order changes the bound
// (estimators/design/order_search.h); this is the search of estimators::SearchOrder with
// the study's objective:
//
//   B_s(p)  the mean over the nine parameters of sensor s's relative full-noise bound
//           [%] (relative_crlb_full_noise_pct of crlb.csv: sim/mean_covariance.h's
//           covariance of the positions' means, visited in the order p)
//   J(p)    = (1/S) sum_s B_s(p) / B_s(listed), the mean over the study's S sensors:
//           below 1 is better than the positions as listed.
//
// At equal total time: the study's positions take T = n0 (N0 / fs + transition_s)
// (n0 positions of N0 samples at fs, a turn of transition_s after each); a set of n
// positions then dwells N = floor((T / n - transition_s) fs) samples at each (a set
// with N < 1 is left out), and each is searched from its own listed order (J relative
// to it), without random orders.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "estimators/design/order_search.h"
#include "experiments/config/study_config.h"

namespace mpcal::experiments {

// B_s(p) of every sensor of the study, in the study's order of sensors, with the
// study's positions visited in `order` (a permutation of 0 .. n-1). Throws ConfigError
// when a sensor has no relative full-noise bound of one of its nine parameters (an
// unobservable parameter, or a true value of 0).
std::vector<double> MeanRelativeFullNoiseBounds(const StudyConfig& config,
                                                std::span<const int> order);

// The search over the orders of one set of positions at one N.
struct SetOrder {
  std::string positions;  // the set's spec, e.g. cube26 or fibonacci:14
  int count = 0;          // its positions
  int samples_per_position = 0;
  estimators::OrderSearchResult search;  // the values are J
  // B_s of each order of `search`, per sensor of the study.
  std::vector<double> listed_bounds, searched_bounds;
  std::vector<std::vector<double>> random_bounds;
  // The set's directions (and own counts, if any) in the searched order.
  std::vector<Eigen::Vector3d> searched_directions;
};

// The order search of the study's own positions at its samples_per_position. Throws
// ConfigError for a study that is not monte_carlo (one design point) or whose bound
// cannot be averaged (MeanRelativeFullNoiseBounds).
SetOrder SearchStudyOrder(const StudyConfig& config,
                          const estimators::OrderSearchOptions& options);

// The study's total time T above [s]. Throws ConfigError when its positions carry
// their own sample counts (the dwell is then not one N).
double StudyTotalTime(const StudyConfig& config);

// The samples per position of n positions at total time T: floor((T / n - tr) fs).
int EqualTimeSamples(double total_s, int n, double sample_rate_hz, double transition_s);

// Each set of `specs` (position set names or CSV paths, as `positions:` takes them) at
// the study's total time, in its searched order; sets too many to dwell one sample are
// left out. Throws ConfigError for a bad spec.
std::vector<SetOrder> SearchEqualTimeOrders(
    const StudyConfig& config, const std::vector<std::string>& specs,
    const estimators::OrderSearchOptions& options);

}  // namespace mpcal::experiments
