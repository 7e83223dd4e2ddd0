// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Monte Carlo check of a plan: its study run in memory (run_study.h, what `mpcal
// run` runs), each target's RMS error against its bound.
//
// The RMS of n unbiased normal errors of std sigma: RMS^2 ~ sigma^2 chi^2_n / n, so
// RMS / sigma has the relative standard error 1 / sqrt(2 n); the interval given is
// ratio (1 -+ 1.96 / sqrt(2 n)) (95 %, the normal approximation, good for n >~ 30).

#include <cstdint>
#include <span>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/studies/plan_target.h"

namespace mpcal::experiments {

struct TargetCheck {
  // The axis of the target with the largest RMS / bound.
  double rms_si = 0.0;
  double bound_si = 0.0;
  double ratio = 0.0;  // rms / bound
  double ratio_low = 0.0, ratio_high = 0.0;
  std::int64_t fits = 0;  // converged fits of that axis
};

// Runs `study` (trials and seed as it says) on `threads` and checks each target.
// Throws ConfigError when a target's parameter has no RMS (no converged fit).
std::vector<TargetCheck> ConfirmPlan(const StudyConfig& study,
                                     std::span<const PlanTarget> targets, int threads);

}  // namespace mpcal::experiments
