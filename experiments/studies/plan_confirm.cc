// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_confirm.h"

#include <cmath>

#include "estimators/base/config_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/studies/run_study.h"

namespace mpcal::experiments {

std::vector<TargetCheck> ConfirmPlan(const StudyConfig& study,
                                     std::span<const PlanTarget> targets, int threads) {
  RunStudyOptions options;
  options.threads = threads;
  const StudyRun run = RunStudy(study, options);
  const std::vector<SummaryRow>& rows = run.points.front().rows;
  std::vector<TargetCheck> checks;
  for (const PlanTarget& target : targets) {
    TargetCheck check;
    for (const int index : target.indices) {
      const ParameterLabel label = LabelOf(target.sensor, index);
      for (const SummaryRow& row : rows) {
        if (row.bound.sensor != SensorName(target.sensor) ||
            row.bound.label.parameter != label.parameter ||
            row.bound.label.axis != label.axis) {
          continue;
        }
        if (!row.rms_error || !row.bound.crlb_full_noise_std) {
          throw ConfigError("plan: the Monte Carlo check of " + target.key +
                            " has no RMS error (no converged fit)");
        }
        const double rms = *row.rms_error / label.si_to_display;
        const double bound = *row.bound.crlb_full_noise_std / label.si_to_display;
        if (check.fits == 0 || rms / bound > check.ratio) {
          check = {.rms_si = rms,
                   .bound_si = bound,
                   .ratio = rms / bound,
                   .fits = row.trials_ok};
        }
      }
    }
    const double half_width = 1.96 / std::sqrt(2.0 * static_cast<double>(check.fits));
    check.ratio_low = check.ratio * (1.0 - half_width);
    check.ratio_high = check.ratio * (1.0 + half_width);
    checks.push_back(check);
  }
  return checks;
}

}  // namespace mpcal::experiments
