// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/navigation_trial.h"

#include <stdexcept>

namespace mpcal::experiments {
namespace {

// One scenario's cells for one calibration: estimate (xi_hat of each sensor) against
// the truths.
void AddScenario(const NavigationPlan& plan, std::size_t scenario,
                 std::span<const estimators::ParamVector> truths,
                 const estimators::ParamVector& accel_estimate,
                 const estimators::ParamVector& gyro_estimate, bool calibrated,
                 std::span<MagnitudeStatistics> cells) {
  const sim::NavigationScenario& s = plan.scenarios[scenario];
  std::array<Eigen::Vector3d, kMaxPlanDurations> strapdown;
  const std::span<Eigen::Vector3d> errors(strapdown.data(), plan.durations_s.size());
  sim::StrapdownPositionErrors(estimators::CalibrationModel(truths[0]),
                               estimators::CalibrationModel(accel_estimate),
                               estimators::CalibrationModel(truths[1]),
                               estimators::CalibrationModel(gyro_estimate), s,
                               plan.durations_s, errors);
  for (std::size_t d = 0; d < plan.durations_s.size(); ++d) {
    const PositionErrorBudget budget = FirstOrderPositionError(
        truths[0], accel_estimate, truths[1], gyro_estimate, s, plan.durations_s[d]);
    const auto cell = [&](int q) -> MagnitudeStatistics& {
      return cells[NavigationCell(plan, scenario, d, calibrated, q)];
    };
    for (int q = 0; q < kNumErrorSources; ++q) {
      cell(q).Add(sim::HorizontalError(budget.by_source[static_cast<std::size_t>(q)]));
    }
    cell(kFirstOrderTotal).Add(sim::HorizontalError(budget.total));
    cell(kStrapdownTotal).Add(sim::HorizontalError(errors[d]));
  }
}

}  // namespace

std::string_view NavigationQuantityName(int quantity) {
  if (quantity == kFirstOrderTotal) return "first_order_total";
  if (quantity == kStrapdownTotal) return "strapdown_total";
  return ErrorSourceName(static_cast<ErrorSource>(quantity));
}

std::size_t NumNavigationCells(const NavigationPlan& plan) {
  return plan.scenarios.size() * plan.durations_s.size() * 2 * kNumNavigationQuantities;
}

std::size_t NavigationCell(const NavigationPlan& plan, std::size_t scenario,
                           std::size_t duration, bool calibrated, int quantity) {
  return ((scenario * plan.durations_s.size() + duration) * 2 + (calibrated ? 1 : 0)) *
             kNumNavigationQuantities +
         static_cast<std::size_t>(quantity);
}

void AddNavigationTrial(const NavigationPlan& plan,
                        std::span<const estimators::ParamVector> truths,
                        std::span<const estimators::Estimate> estimates,
                        std::span<MagnitudeStatistics> cells) {
  if (plan.durations_s.size() > kMaxPlanDurations || truths.size() < 2 ||
      estimates.size() < 2 || cells.size() != NumNavigationCells(plan)) {
    throw std::invalid_argument("AddNavigationTrial: the plan does not fit the cells");
  }
  const bool calibrated = estimates[0].ok() && estimates[1].ok();
  const estimators::ParamVector none = estimators::ParamVector::Zero();
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s) {
    AddScenario(plan, s, truths, none, none, false, cells);
    if (calibrated) {
      AddScenario(plan, s, truths, estimates[0].xi, estimates[1].xi, true, cells);
    }
  }
}

}  // namespace mpcal::experiments
