// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// navigation.csv and the report's navigation section: the position error the
// residuals leave after each outage (engine/navigation_trial.h), one row per
// scenario x duration x calibration x quantity.

#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "experiments/engine/accumulator.h"
#include "experiments/engine/navigation_trial.h"

namespace mpcal::experiments {

struct NavigationRow {
  std::string_view scenario;
  double duration_s = 0.0;
  bool calibrated = false;
  std::string_view quantity;
  std::int64_t trials = 0;
  std::optional<double> mean_m, rms_m, rms_ci_low_m, rms_ci_high_m;
  std::array<std::optional<double>, 4> quantile_m;  // kNavigationPerMille
};

// p5, p50, p95, p99 of the horizontal error, numerator / 1000.
inline constexpr std::array<int, 4> kNavigationPerMille = {50, 500, 950, 990};

std::vector<NavigationRow> BuildNavigationRows(
    const NavigationPlan& plan, std::span<const MagnitudeStatistics> cells);
void WriteNavigationCsv(std::ostream& out, const std::vector<NavigationRow>& rows);
// The report's section: per scenario, the total (strapdown and first order) and
// the largest source after calibration, calibrated against not, per duration.
std::string RenderNavigationSection(const NavigationPlan& plan,
                                    const std::vector<NavigationRow>& rows);

}  // namespace mpcal::experiments
