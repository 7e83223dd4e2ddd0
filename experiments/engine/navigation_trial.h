// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The navigation error of each trial's residuals, as cells of statistics: for each
// scenario, outage duration and calibration (the fits' residuals, or none: the raw
// sensor, estimate 0), the horizontal position error [m] of each error source of
// the first-order budget (experiments/navigation/navigation_error.h, [Paper,
// Eq. (1)]), their sum, and the full strapdown propagation (sim/strapdown.h) of the
// same residuals. A calibrated cell counts the trials whose two fits converged; an
// uncalibrated one every trial.

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "estimators/model/estimate.h"
#include "experiments/engine/accumulator.h"
#include "experiments/navigation/navigation_error.h"
#include "sim/strapdown.h"

namespace mpcal::experiments {

struct NavigationPlan {
  std::vector<std::string> scenario_names;
  std::vector<sim::NavigationScenario> scenarios;
  std::vector<double> durations_s;  // strictly ascending, > 0
};

// The quantities of a cell: the six sources, then the two totals.
inline constexpr int kFirstOrderTotal = kNumErrorSources;
inline constexpr int kStrapdownTotal = kNumErrorSources + 1;
inline constexpr int kNumNavigationQuantities = kNumErrorSources + 2;
// "first_order_total" / "strapdown_total" / ErrorSourceName.
std::string_view NavigationQuantityName(int quantity);

// At most this many durations (a trial's strapdown holds them on the stack).
inline constexpr std::size_t kMaxPlanDurations = 32;

std::size_t NumNavigationCells(const NavigationPlan& plan);
// The cell of (scenario, duration, calibrated, quantity).
std::size_t NavigationCell(const NavigationPlan& plan, std::size_t scenario,
                           std::size_t duration, bool calibrated, int quantity);

// One trial into `cells` (NumNavigationCells of them): the accelerometer's truth
// and fit first, then the gyroscope's.
void AddNavigationTrial(const NavigationPlan& plan,
                        std::span<const estimators::ParamVector> truths,
                        std::span<const estimators::Estimate> estimates,
                        std::span<MagnitudeStatistics> cells);

}  // namespace mpcal::experiments
