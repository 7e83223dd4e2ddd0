// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The gyroscope's turntable in the texts of a plan (plan_report.h): its rate, how it
// was chosen, and its senses (plan_candidates.h PlanTurntableRate).

#include <string>

#include "experiments/studies/plan_report.h"

namespace mpcal::experiments {

// " at 30 deg/s, one sense" for a choice's line ("" without a gyroscope).
std::string TurntableWords(const PlanChoice& choice);

// plan.md's paragraph for the technician: the rate and why, the sense or both at
// every position ("" without a gyroscope on a turntable, or by integration).
std::string TurntableProcedure(const Plan& plan, const PlanChoice& best);

}  // namespace mpcal::experiments
