// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/plan_command.h"

#include <iostream>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/units.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/plan_report.h"

namespace mpcal::experiments {

CLI::App* AddPlanCommand(CLI::App& app, PlanArgs& args) {
  CLI::App* plan = app.add_subcommand(
      "plan",
      "find the shortest procedure on a rig whose Cramer-Rao bound meets every "
      "--target: the method, the positions (named sets and the design search's best "
      "N, in a nearest-neighbour visiting order, searched further under drift) and the "
      "samples per position, for the "
      "least total time n N/fs + (n-1) r (r: a remount on a turntable, a transition on "
      "a fixture or by hand; turning both ways at each position adds n N/fs + n "
      "--reverse-s); checks it by Monte Carlo, prints the "
      "next best plans and what halving each target costs; with --out writes plan.md "
      "(the procedure: fixture roll/pitch or cube face/edge/corner of each position, "
      "dwell, order, turntable rate and senses, total time), plan.yaml (its study, for "
      "run and crlb) and positions.csv. Methods by --rig: turntable: accelerometer "
      "SPM, MSPM or MPM (SPM scored by its estimator's own covariance, which its "
      "faces' Cramer-Rao bound understates), gyroscope MMPM (at the fastest rate "
      "within --max-rate-dps, one sense or both); fixture: accelerometer SPM, MSPM or "
      "MPM; "
      "handheld: accelerometer MPM, gyroscope by integration (each trial a whole log "
      "of the poses moved by hand, with the accelerometer by MPM and the study's "
      "log.initial_static_s first: the total time adds it). "
      "Exit 1 when no plan within the limits meets the targets (the message names "
      "each target and the closest any plan gets)");
  AddStudyArgs(*plan, args.study);
  plan->add_option("--target", args.targets,
                   "KEY<=VALUE[UNIT], repeatable: the largest 1-sigma (RMS) error of "
                   "SENSOR.PARAMETER[.AXIS] (every axis when none), e.g. "
                   "accelerometer.nonorthogonality<=0.01deg, "
                   "accelerometer.scale_factor.x<=50ppm, gyroscope.bias<=0.005dps; "
                   "units: scale_factor ppm, % or none; bias mg, ug, g, mps2 or dps, "
                   "dph, rps; nonorthogonality deg, arcsec, mrad, rad")
      ->required();
  WithChoices(plan->add_option("--rig", args.rig,
                               "turntable (default), fixture or handheld: which methods "
                               "are possible"),
              NamedChoices({PlanRig::kTurntable, PlanRig::kFixture, PlanRig::kHandheld},
                           PlanRigName));
  plan->add_option("--max-tilt-deg", args.max_tilt_deg,
                   "largest tilt of the reference from +z the rig reaches (90: never "
                   "upside down); sets beyond it are not considered")
      ->check(DecimalInRange(1.0, 180.0));
  plan->add_option(
          "--remount-s", args.remount_s,
          "time of one remount (default 10): the sensor, in its cube or bracket, "
          "taken off and clamped again on its next face, edge or corner; how a "
          "turntable (one axis) goes from one position to the next")
      ->check(DecimalInRange(0.0, 1e6));
  plan->add_option("--transition-s", args.transition_s,
                   "time of one transition (default 10): the sensor turned to the next "
                   "position without taking it out, by the two-axis fixture's roll and "
                   "pitch (--rig fixture) or by hand (--rig handheld); with a gyroscope "
                   "target by hand it is the move the integration integrates and "
                   "replaces the study's log.motion_s (default: log.motion_s)")
      ->check(DecimalInRange(0.0, 1e6));
  plan->add_option("--yield", args.yield_pct,
                   "PERCENT in (0, 100): each target becomes a limit on a calibrated "
                   "sensor's error |estimate - true| (a spec) and at least this share "
                   "of the sensors (of the study's population_sd, or one sensor under "
                   "fresh noise) must meet every target of their kind; plan.yaml gets "
                   "the targets as its spec and the check reports the yield with its "
                   "exact (Clopper-Pearson) 95 % interval")
      ->check(DecimalInRange(0.0, 100.0));
  plan->add_option("--max-total-s", args.max_total_s,
                   "longest total time on the rig (default 3600)")
      ->check(DecimalInRange(1e-3, 1e9));
  plan->add_option("--max-rate-dps", args.max_rate_dps,
                   "fastest the turntable turns: the gyroscope's rate is the fastest "
                   "within it (and within the gyroscope's full scale, "
                   "log.gyroscope_full_scale_dps), as the bound never rises with the "
                   "rate; default: the study's turntable_rate_dps")
      ->check(DecimalInRange(0.001, 100000.0));
  plan->add_option("--reverse-s", args.reverse_s,
                   "time to stop the turntable and turn it the other way (default 2), "
                   "for the plans that turn both ways at every position")
      ->check(DecimalInRange(0.0, 1e6));
  plan->add_option("--trials", args.trials,
                   "trials of the Monte Carlo check (default 200: RMS/bound to ~5 %; "
                   "100 for a gyroscope by integration, whose trials fit a whole log "
                   "each: ~7 %; 0: no check)")
      ->transform(IntegerInRange(0, 1000000));
  plan->add_option("--threads", args.threads, "threads of the check (default 1)")
      ->transform(IntegerInRange(1, 1024));
  return plan;
}

int PlanCommand(const PlanArgs& args) {
  const StudyConfig config = LoadStudyConfig(args.study.config, args.study.overrides);
  PlanOptions options;
  options.rig = args.rig;
  options.max_tilt_deg = args.max_tilt_deg;
  options.remount_s = args.remount_s;
  options.transition_s = args.transition_s;
  options.yield_pct = args.yield_pct;
  options.max_total_s = args.max_total_s;
  if (args.max_rate_dps) options.max_rate_radps = DegToRad(*args.max_rate_dps);
  options.reverse_s = args.reverse_s;
  for (const std::string& text : args.targets) {
    options.targets.push_back(ParsePlanTarget(text));
  }
  const Activity activity("planning study '" + config.name + "'");
  const Plan plan =
      MakePlan(config, options, {.trials = args.trials, .threads = args.threads});
  if (!plan.reached()) {
    std::cerr << "mpcal: error: " << UnreachableText(plan) << "\n";
    return kExitRuntime;
  }
  std::cout << PlanText(plan);
  if (args.study.out.empty()) {
    std::cout << "\nno --out: nothing written\n";
    return kExitOk;
  }
  OutputFolder folder(args.study.out, StudyInputFiles(config, args.study.config));
  folder.Claim(std::vector<std::string>{"plan.md", "plan.yaml", "positions.csv"});
  WriteFileAtomically(folder.path() / "plan.md", PlanMarkdown(plan));
  WriteFileAtomically(folder.path() / "plan.yaml",
                      WriteStudyYaml(plan.study, "the plan of: " + args.command_line));
  WriteFileAtomically(folder.path() / "positions.csv", PlanPositionsCsv(plan));
  folder.Commit();
  std::cout << "\nwrote plan.md, plan.yaml and positions.csv in " << args.study.out
            << "\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
