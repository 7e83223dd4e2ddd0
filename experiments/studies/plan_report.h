// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal plan` end to end: the search (plan_search.h), the chosen plan's study, its
// Monte Carlo check (plan_confirm.h), what tightening each target by 2x costs, and
// the texts: what the command prints and plan.md, the procedure a technician
// follows.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/studies/plan_confirm.h"
#include "experiments/studies/plan_search.h"

namespace mpcal::experiments {

// The Monte Carlo check's trials by default: 200 (RMS/bound to ~5 %), and 100 for a
// handheld gyroscope, each of whose trials fits a whole log (about 20 ms on 100 000
// samples; RMS/bound to ~7 %).
inline constexpr std::int64_t kPlanTrials = 200;
inline constexpr std::int64_t kIntegrationTrials = 100;

struct PlanRunOptions {
  // Of the Monte Carlo check; 0: none; absent: kPlanTrials or kIntegrationTrials.
  std::optional<std::int64_t> trials;
  int threads = 1;
};

struct Plan {
  PlanOptions options;
  // The 1-sigma limits the search meets: the targets, or for a yield SigmaTargets.
  std::vector<PlanTarget> sigma_targets;
  StudyConfig base;                 // PlanBaseStudy
  PlanResult result;                // the choices, best first; none: unreachable
  StudyConfig study;                // the best choice's (plan.yaml); the base when none
  std::vector<TargetCheck> checks;  // per target; empty without a check
  std::vector<YieldCheck> yields;   // per sensor, with a yield and a check
  PlanOrder order;                  // the best choice's order search (under drift)
  // Per target: the best choice with that target's limit halved (none: unreachable).
  std::vector<std::optional<PlanChoice>> tightened;

  bool reached() const { return !result.choices.empty(); }
};

// Searches, and when a choice meets every target, checks it and prices the
// tightenings. The study's trials become run.trials (its seed stays). Throws
// ConfigError for bad options or a study the plan cannot take.
Plan MakePlan(const StudyConfig& study, const PlanOptions& options,
              const PlanRunOptions& run);

// What `mpcal plan` prints: the best choice with each target's bound, the Monte
// Carlo check, the alternatives, the tightenings; or, unreachable, which targets
// are and the closest each gets within the limits.
std::string PlanText(const Plan& plan);
// The message of an unreachable plan (one line per target missed).
std::string UnreachableText(const Plan& plan);
// plan.md: the procedure.
std::string PlanMarkdown(const Plan& plan);
// positions.csv: the positions in the order visited (the format `positions:` reads).
std::string PlanPositionsCsv(const Plan& plan);

// "mpm", "mmpm", "integration", ... of sensor `i` of the base study in the choice.
std::string_view ChoiceMethod(const StudyConfig& base, const PlanChoice& choice,
                              std::size_t i);
// ChoiceMethod of each sensor of the choice: "accelerometer mpm, gyroscope mmpm".
std::string ChoiceMethods(const StudyConfig& base, const PlanChoice& choice);

}  // namespace mpcal::experiments
