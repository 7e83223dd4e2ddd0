// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Monte Carlo check of a plan: its study run in memory (run_study.h, what `mpcal
// run` runs), each target's RMS error against the bound the plan scored it by (its
// full-noise Cramer-Rao bound; SPM's: its estimator's covariance, plan_search.h).
//
// The RMS of n unbiased normal errors of std sigma: RMS^2 ~ sigma^2 chi^2_n / n, so
// RMS / sigma has the relative standard error 1 / sqrt(2 n). A target of k axes
// takes the ratio over them, r = sqrt(mean_i (RMS_i / sigma_i)^2) (the worst axis's
// would be biased up by the choice); its interval is r (1 -+ 1.96 / sqrt(2 n)), that
// of one axis (95 %, the normal approximation, good for n >~ 30): the axes of one
// trial are correlated, so k n independent errors would claim too narrow a one.

#include <cstdint>
#include <span>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/output/summary.h"
#include "experiments/studies/plan_target.h"

namespace mpcal::experiments {

struct TargetCheck {
  double rms_si = 0.0;    // the largest RMS of its axes
  double bound_si = 0.0;  // the largest bound of its axes
  double ratio = 0.0;     // r above
  double ratio_low = 0.0, ratio_high = 0.0;
  std::int64_t fits = 0;  // the fewest converged fits of its axes
};

// The share of one sensor's trials (each a sensor of the study's population, or the
// one sensor under fresh noise) with every parameter within its spec (a failed fit is
// out), and its exact 95 % interval (BinomialYield, [ClopperPearson1934]).
struct YieldCheck {
  sim::SensorKind sensor = sim::SensorKind::kAccelerometer;
  std::int64_t within = 0, trials = 0;
  Yield yield;
};

struct PlanCheck {
  std::vector<TargetCheck> targets;  // per target
  std::vector<YieldCheck> yields;    // per sensor with a spec
};

// Runs `study` (trials and seed as it says) on `threads` and checks each target,
// and the yield of each sensor with a spec. Throws ConfigError when a target's
// parameter has no RMS (no converged fit).
PlanCheck ConfirmPlan(const StudyConfig& study, std::span<const PlanTarget> targets,
                      int threads);

}  // namespace mpcal::experiments
