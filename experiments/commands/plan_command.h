// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal plan STUDY --target KEY<=VALUE ...`: the shortest procedure on a rig whose
// bound meets every target, checked by Monte Carlo (studies/plan_report.h); with
// --out writes plan.md, plan.yaml and positions.csv. Exit 1 when no plan within the
// limits meets the targets.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "experiments/commands/cli.h"
#include "experiments/studies/plan_search.h"

namespace mpcal::experiments {

struct PlanArgs {
  StudyArgs study;
  std::vector<std::string> targets;
  PlanRig rig = PlanRig::kTurntable;
  std::optional<double> max_tilt_deg;
  double remount_s = 10.0;
  std::optional<double> transition_s;  // absent: PlanOptions' default
  std::optional<double> yield_pct;
  double max_total_s = 3600.0;
  std::optional<double> max_rate_dps;
  double reverse_s = 2.0;
  std::optional<std::int64_t> trials;  // absent: PlanRunOptions' default
  int threads = 1;
  std::string command_line;  // recorded in plan.yaml's comment
};

CLI::App* AddPlanCommand(CLI::App& app, PlanArgs& args);
// Prints the plan (and writes it with --out); returns the exit status: 1 when no plan
// meets the targets. Throws ConfigError for a bad study, target or flag.
int PlanCommand(const PlanArgs& args);

}  // namespace mpcal::experiments
