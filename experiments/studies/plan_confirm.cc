// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_confirm.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "estimators/base/config_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/studies/run_study.h"
#include "experiments/studies/study_bound.h"

namespace mpcal::experiments {

namespace {

bool IsRowOf(const CrlbRow& row, const PlanTarget& target, const ParameterLabel& label) {
  return row.sensor == SensorName(target.sensor) &&
         row.label.parameter == label.parameter && row.label.axis == label.axis;
}

// The RMS and the bound of parameter `index` of the target's sensor (display unit):
// the summary row's RMS, the estimator row's full-noise bound (what the plan
// scored); ConfigError when either is missing.
std::pair<const SummaryRow&, double> RowOf(const std::vector<SummaryRow>& rows,
                                           const std::vector<CrlbRow>& bounds,
                                           const PlanTarget& target, int index) {
  const ParameterLabel label = LabelOf(target.sensor, index);
  const auto bound = std::find_if(bounds.begin(), bounds.end(), [&](const CrlbRow& b) {
    return IsRowOf(b, target, label) && b.crlb_full_noise_std;
  });
  for (const SummaryRow& row : rows) {
    if (IsRowOf(row.bound, target, label) && row.rms_error && bound != bounds.end()) {
      return {row, *bound->crlb_full_noise_std};
    }
  }
  throw ConfigError("plan: the Monte Carlo check of " + target.key + " has no RMS of " +
                    std::string(label.parameter) + " " + std::string(label.axis) +
                    " (no converged fit)");
}

std::vector<YieldCheck> YieldChecks(const StudyConfig& study,
                                    const StudyAccumulator& accumulator) {
  std::vector<YieldCheck> yields;
  for (std::size_t k = 0; k < study.sensors.size(); ++k) {
    if (!study.sensors[k].has_spec()) continue;
    const SensorAccumulator& acc = accumulator.sensors[k];
    YieldCheck check{.sensor = study.sensors[k].kind,
                     .within = acc.all_within_spec,
                     .trials = acc.ok() + acc.failed(),
                     .yield = {}};
    if (check.trials > 0) check.yield = BinomialYield(check.within, check.trials);
    yields.push_back(check);
  }
  return yields;
}

std::vector<TargetCheck> TargetChecks(const std::vector<SummaryRow>& rows,
                                      const std::vector<CrlbRow>& bounds,
                                      std::span<const PlanTarget> targets) {
  std::vector<TargetCheck> checks;
  for (const PlanTarget& target : targets) {
    TargetCheck check;
    double sum_squares = 0.0;
    for (const int index : target.indices) {
      const auto [row, bound_display] = RowOf(rows, bounds, target, index);
      const double si_to_display = row.bound.label.si_to_display;
      const double rms = *row.rms_error / si_to_display;
      const double bound = bound_display / si_to_display;
      sum_squares += (rms / bound) * (rms / bound);
      check.rms_si = std::max(check.rms_si, rms);
      check.bound_si = std::max(check.bound_si, bound);
      check.fits = check.fits == 0 ? row.trials_ok : std::min(check.fits, row.trials_ok);
    }
    check.ratio = std::sqrt(sum_squares / static_cast<double>(target.indices.size()));
    const double half_width = 1.96 / std::sqrt(2.0 * static_cast<double>(check.fits));
    check.ratio_low = check.ratio * (1.0 - half_width);
    check.ratio_high = check.ratio * (1.0 + half_width);
    checks.push_back(check);
  }
  return checks;
}

}  // namespace

PlanCheck ConfirmPlan(const StudyConfig& study, std::span<const PlanTarget> targets,
                      int threads) {
  RunStudyOptions options;
  options.threads = threads;
  const StudyRun run = RunStudy(study, options);
  return {.targets =
              TargetChecks(run.points.front().rows, StudyEstimatorRows(study), targets),
          .yields = YieldChecks(study, run.points.front().accumulator)};
}

}  // namespace mpcal::experiments
