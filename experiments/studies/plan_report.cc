// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_report.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/design/fixture_pose.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/output/fixture_table.h"
#include "experiments/studies/plan_turntable_text.h"

namespace mpcal::experiments {
namespace {

// How many alternatives beside the best are printed.
constexpr std::size_t kAlternatives = 3;

std::string InUnit(double si, const PlanTarget& target) {
  if (!std::isfinite(si)) return "unobservable";
  return ReadableNumber(si / target.si_per_unit) +
         (target.unit.empty() ? "" : " " + target.unit);
}

// 0 .. n-1: the positions of a plan are stored in their visiting order.
std::vector<int> ListedOrder(std::size_t n) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  return order;
}

std::string Seconds(double s) { return ReadableNumber(s) + " s"; }

std::string ChoiceLine(const Plan& plan, const PlanChoice& c) {
  std::ostringstream line;
  line << ChoiceMethods(plan.base, c) << " on " << c.candidate.set_label
       << TurntableWords(c) << ": " << c.candidate.positions.directions.size()
       << " positions x " << (c.candidate.both_senses ? "2 x " : "")
       << c.samples_per_position << " samples ("
       << Seconds(c.samples_per_position / plan.base.sample_rate_hz) << "), total "
       << Seconds(c.total_s);
  return line.str();
}

std::string BoundsList(const Plan& plan, const PlanChoice& c) {
  std::string list;
  for (std::size_t t = 0; t < plan.options.targets.size(); ++t) {
    list += (t == 0 ? "" : ", ") + plan.options.targets[t].key + " " +
            InUnit(c.bound_si[t], plan.options.targets[t]);
  }
  return list;
}

// "a remount of 10 s": how the rig goes from one position to the next.
std::string ChangeText(const Plan& plan) {
  return std::string(RemountsBetweenPositions(plan.options.rig) ? "a remount"
                                                                : "a transition") +
         " of " + Seconds(BetweenPositionsSeconds(plan.base, plan.options));
}

// What a change of position is on the rig, for the technician (the rule of
// plan_candidates.h RemountsBetweenPositions).
std::string ChangeRule(const Plan& plan) {
  if (IntegratesGyroscope(plan.base)) {
    return "move by hand to the next pose within log.motion_s (" +
           Seconds(plan.base.log.motion_s) +
           ", one smooth turn from rest to rest: the gyroscope integrates it), then "
           "hold it still for the dwell.";
  }
  switch (plan.options.rig) {
    case PlanRig::kFixture:
      return "a transition turns the fixture's roll and pitch to the next position, the "
             "sensor staying in it (a remount, taking the sensor out, is never needed: "
             "the two axes reach every direction).";
    case PlanRig::kHandheld:
      return "a transition turns the sensor by hand to the next pose, without a "
             "remount.";
    case PlanRig::kTurntable:
      break;
  }
  return "a remount takes the sensor (in its cube or bracket) off the table, turns it "
         "to the next face, edge or corner and clamps it again (the table has one "
         "axis: it cannot turn the sensor to the next position by itself).";
}

std::string YieldText(const PlanOptions& options) {
  return NumberText(*options.yield_pct) + " %";
}

bool UsesSixPosition(const PlanChoice& c) {
  return std::find(c.candidate.methods.begin(), c.candidate.methods.end(),
                   estimators::Method::kSixPosition) != c.candidate.methods.end();
}

// What "bound" means in the texts (plan_search.h): SPM's own covariance where a
// choice uses it.
std::string BoundMeaning(const std::vector<PlanChoice>& choices) {
  std::string meaning = "the Cramer-Rao bound of the study's whole noise model";
  if (std::any_of(choices.begin(), choices.end(), UsesSixPosition)) {
    meaning +=
        " (SPM: its estimator's own covariance, which reads each axis at its two faces "
        "only; the bound of the faces that `mpcal crlb` prints is sqrt(3) smaller for "
        "the bias)";
  }
  return meaning;
}

// The handheld gyroscope's first rest, before the first dwell ("" on other rigs).
std::string StartText(const Plan& plan) {
  if (!IntegratesGyroscope(plan.base)) return "";
  return "Start: hold the sensor still in the first pose for log.initial_static_s (" +
         Seconds(StartSeconds(plan.base)) +
         ", where the integration observes the gyroscope's bias) before its dwell; "
         "the start times below count from the end of it.\n\n";
}

std::string Header(const Plan& plan) {
  std::ostringstream text;
  text << "plan for study '" << plan.base.name << "' on a "
       << PlanRigName(plan.options.rig) << " (" << ChangeText(plan)
       << " between positions, ";
  if (IntegratesGyroscope(plan.base)) {
    text << Seconds(StartSeconds(plan.base)) << " static first, ";
  }
  text << "at most " << Seconds(plan.options.max_total_s);
  if (plan.options.max_tilt_deg) {
    text << ", tilt <= " << NumberText(*plan.options.max_tilt_deg) << " deg";
  }
  if (plan.options.yield_pct) text << ", a yield of " << YieldText(plan.options);
  if (plan.options.max_rate_radps) {
    text << ", the table at most "
         << ReadableNumber(RadToDeg(*plan.options.max_rate_radps)) << " deg/s";
  }
  text << "): " << plan.result.candidates << " methods x position sets searched; "
       << (plan.options.yield_pct
               ? "a target limits every sensor's error |estimate - true|, met by the "
                 "yield's share of them (1-sigma limits by Sidak's inequality)"
               : "a target limits the 1-sigma (RMS) error")
       << ", against " << BoundMeaning(plan.result.choices) << "\n";
  return text.str();
}

std::string CheckLines(const Plan& plan) {
  std::ostringstream text;
  text << "Monte Carlo check (" << plan.study.trials << " trials, seed "
       << plan.study.seed
       << "): the largest RMS and bound of each target's axes, and RMS / bound over "
          "them (root mean square) with its 95 % interval (1.96/sqrt(2 n) relative)\n";
  for (std::size_t t = 0; t < plan.checks.size(); ++t) {
    const TargetCheck& c = plan.checks[t];
    const PlanTarget& target = plan.options.targets[t];
    text << "  " << target.text << ": RMS " << InUnit(c.rms_si, target) << ", bound "
         << InUnit(c.bound_si, target) << ", RMS/bound " << ReadableNumber(c.ratio)
         << " [" << ReadableNumber(c.ratio_low) << ", " << ReadableNumber(c.ratio_high)
         << "]\n";
  }
  for (const YieldCheck& y : plan.yields) {
    text << "  yield of the " << SensorName(y.sensor) << ": " << y.within << " of "
         << y.trials << " trials within every target, " << ReadableNumber(y.yield.pct)
         << " % (exact 95 % interval " << ReadableNumber(y.yield.ci_low_pct) << " - "
         << ReadableNumber(y.yield.ci_high_pct) << " %; asked " << YieldText(plan.options)
         << ")\n";
  }
  return text.str();
}

// ": bound X", and with a yield the 1-sigma limit it takes.
std::string BoundLine(const Plan& plan, std::size_t t, double bound_si) {
  const PlanTarget& target = plan.options.targets[t];
  std::string line = target.text + ": bound " + InUnit(bound_si, target);
  if (plan.options.yield_pct) {
    line += " (1-sigma at most " + InUnit(plan.sigma_targets[t].limit_si, target) +
            " for the yield)";
  }
  return line;
}

// Whether the order mattered: white noise, or what the search under drift found.
std::string OrderText(const Plan& plan) {
  const PlanOrder& o = plan.order;
  if (IntegratesGyroscope(plan.base)) {
    return "Order: nearest-neighbour, for short moves by hand; the gyroscope's "
           "integration sees the moves, so the bound is this order's (another order "
           "is another log, not searched).";
  }
  if (!o.searched) {
    return "Order: under white noise the order does not change the bound; the "
           "nearest-neighbour order keeps the turns short.";
  }
  const std::string ratios = "the worst target's bound over its limit " +
                             ReadableNumber(o.listed) + " in the nearest-neighbour order";
  if (!o.adopted) {
    return "Order: under drift the order changes the bound; a swap search over the "
           "visiting orders found none better than the nearest-neighbour order (" +
           ratios + ").";
  }
  return "Order: under drift the order changes the bound; a swap search over the "
         "visiting orders (" +
         std::to_string(o.swaps) + " swaps) lowered " + ratios + " to " +
         ReadableNumber(o.found) + ", and the dwell was searched again in this order.";
}

// plan.md's yield paragraph: what the plan asks and what its check found.
std::string YieldMarkdown(const Plan& plan) {
  if (!plan.options.yield_pct) return "";
  std::ostringstream md;
  md << "\nYield: at least " << YieldText(plan.options)
     << " of the sensors meet every target of their kind, each target a limit on "
        "|estimate - true|; the plan meets it with 1-sigma limits from Sidak's "
        "inequality (every limited parameter missing equally often).";
  for (const YieldCheck& y : plan.yields) {
    md << " Monte Carlo: " << y.within << " of " << y.trials << " "
       << SensorName(y.sensor) << " trials within every target, "
       << ReadableNumber(y.yield.pct) << " % (exact 95 % interval "
       << ReadableNumber(y.yield.ci_low_pct) << " – "
       << ReadableNumber(y.yield.ci_high_pct) << " %).";
  }
  md << "\n";
  return md.str();
}

std::string TighteningLines(const Plan& plan) {
  std::ostringstream text;
  const double best_s = plan.result.choices.front().total_s;
  text << "tightening one target by 2x:\n";
  for (std::size_t t = 0; t < plan.tightened.size(); ++t) {
    const PlanTarget halved = ScaledTarget(plan.options.targets[t], 0.5);
    text << "  " << halved.text << ": ";
    if (const auto& c = plan.tightened[t]) {
      text << Seconds(c->total_s) << " (" << ReadableNumber(c->total_s / best_s) << "x), "
           << ChoiceLine(plan, *c) << "\n";
    } else {
      text << "no plan within " << Seconds(plan.options.max_total_s) << "\n";
    }
  }
  return text.str();
}

}  // namespace

std::string_view ChoiceMethod(const StudyConfig& base, const PlanChoice& choice,
                              std::size_t i) {
  const SensorStudyConfig& sensor = base.sensors[i];
  if (sensor.integration) return MethodLabelOf(sensor);
  return MethodLabel(sensor.kind, choice.candidate.methods[i]);
}

std::string ChoiceMethods(const StudyConfig& base, const PlanChoice& choice) {
  std::string text;
  for (std::size_t i = 0; i < base.sensors.size(); ++i) {
    text += (i == 0 ? "" : ", ") + std::string(SensorName(base.sensors[i].kind)) + " " +
            std::string(ChoiceMethod(base, choice, i));
  }
  return text;
}

Plan MakePlan(const StudyConfig& study, const PlanOptions& options,
              const PlanRunOptions& run) {
  Plan plan;
  plan.options = options;
  plan.base = PlanBaseStudy(study, options);
  plan.sigma_targets = SigmaTargets(options.targets, options.yield_pct);
  const std::int64_t trials = run.trials.value_or(
      IntegratesGyroscope(plan.base) ? kIntegrationTrials : kPlanTrials);
  if (trials > 0) plan.base.trials = trials;
  const std::vector<PlanCandidate> candidates = PlanCandidates(plan.base, options);
  plan.result = SearchPlan(plan.base, candidates, plan.sigma_targets, options);
  plan.result.candidates = static_cast<int>(candidates.size());
  plan.study = plan.base;
  if (!plan.reached()) return plan;
  plan.order = SearchPlanOrder(plan.base, plan.result.choices.front(), plan.sigma_targets,
                               options);
  plan.study = PlanStudy(plan.base, plan.result.choices.front());
  plan.study.name = plan.base.name + "_plan";
  if (trials > 0) {
    PlanCheck check = ConfirmPlan(plan.study, options.targets, run.threads);
    plan.checks = std::move(check.targets);
    plan.yields = std::move(check.yields);
  }
  for (std::size_t t = 0; t < options.targets.size(); ++t) {
    std::vector<PlanTarget> tighter = options.targets;
    tighter[t] = ScaledTarget(tighter[t], 0.5);
    PlanResult r = SearchPlan(plan.base, candidates,
                              SigmaTargets(tighter, options.yield_pct), options);
    plan.tightened.push_back(r.choices.empty() ? std::nullopt
                                               : std::optional(r.choices.front()));
  }
  return plan;
}

std::string UnreachableText(const Plan& plan) {
  std::ostringstream text;
  text << "no plan meets the targets on --rig " << PlanRigName(plan.options.rig)
       << " within --max-total-s " << NumberText(plan.options.max_total_s);
  if (plan.options.max_tilt_deg) {
    text << " and --max-tilt-deg " << NumberText(*plan.options.max_tilt_deg);
  }
  text << " (" << plan.result.candidates << " methods x position sets searched)";
  const std::string reason = NoMethodReason(plan.base, plan.options);
  if (!reason.empty()) return text.str() + ": " + reason;
  for (std::size_t t = 0; t < plan.options.targets.size(); ++t) {
    const PlanTarget& target = plan.options.targets[t];
    const double closest = plan.result.closest_si[t];
    text << "\n  " << target.text << ": "
         << (closest <= plan.sigma_targets[t].limit_si
                 ? "met alone, at best "
                 : "not met; alone, the closest any plan gets is ")
         << InUnit(closest, target);
    if (plan.options.yield_pct) {
      text << " (1-sigma at most " << InUnit(plan.sigma_targets[t].limit_si, target)
           << " for the yield)";
    }
  }
  return text.str();
}

std::string PlanText(const Plan& plan) {
  if (!plan.reached()) return Header(plan) + UnreachableText(plan) + "\n";
  const PlanChoice& best = plan.result.choices.front();
  std::ostringstream text;
  text << Header(plan) << "\nbest: " << ChoiceLine(plan, best) << "\n";
  for (std::size_t t = 0; t < plan.options.targets.size(); ++t) {
    text << "  " << BoundLine(plan, t, best.bound_si[t]) << "\n";
  }
  text << "  " << OrderText(plan) << "\n";
  if (!plan.checks.empty()) text << "\n" << CheckLines(plan);
  text << "\nnext best:\n";
  for (std::size_t k = 1; k < plan.result.choices.size() && k <= kAlternatives; ++k) {
    const PlanChoice& c = plan.result.choices[k];
    text << "  " << ChoiceLine(plan, c) << "; " << BoundsList(plan, c) << "\n";
  }
  text << "\n" << TighteningLines(plan);
  return text.str();
}

std::string PlanMarkdown(const Plan& plan) {
  const PlanChoice& best = plan.result.choices.front();
  const auto& u = best.candidate.positions.directions;
  const double dwell_s = best.samples_per_position / plan.base.sample_rate_hz;
  const int senses = SensesOf(best.candidate);
  const double reverse_s = senses > 1 ? plan.options.reverse_s : 0.0;
  const double n = static_cast<double>(u.size());
  std::ostringstream md;
  md << "# Calibration procedure: " << plan.base.name << "\n\n"
     << "Rig: " << PlanRigName(plan.options.rig)
     << ". Methods: " << ChoiceMethods(plan.base, best)
     << ". Positions: " << best.candidate.set_label << ", " << u.size() << " of them, in "
     << (plan.order.adopted
             ? "the order searched under drift, from the nearest-neighbour "
               "order"
             : "nearest-neighbour order")
     << " (from the position nearest level, each next the nearest one not yet visited; "
     << ReadableNumber(RadToDeg(estimators::TotalTurnRad(u, ListedOrder(u.size()))))
     << " deg of turns in all).\n\n"
     << OrderText(plan) << "\n\n"
     << "At each position: " << best.samples_per_position << " samples at "
     << NumberText(plan.base.sample_rate_hz) << " Hz (" << Seconds(dwell_s)
     << "); between two positions " << ChangeText(plan) << ": " << ChangeRule(plan)
     << " Total time on the rig: " << Seconds(best.total_s) << " ("
     << (IntegratesGyroscope(plan.base)
             ? Seconds(StartSeconds(plan.base)) + " static first, "
             : "")
     << Seconds(dwell_s * senses * n) << " recording, " << u.size() - 1
     << (RemountsBetweenPositions(plan.options.rig) ? " remounts" : " transitions")
     << " of " << Seconds(BetweenPositionsSeconds(plan.base, plan.options))
     << (senses > 1
             ? ", " + std::to_string(u.size()) + " reversals of " + Seconds(reverse_s)
             : "")
     << ").\n\n"
     << StartText(plan) << TurntableProcedure(plan, best)
     << (TurntableProcedure(plan, best).empty() ? "" : "\n") << FixtureConvention()
     << "\n\n"
     << FixtureTable(u, {.samples_per_position = best.samples_per_position,
                         .sample_rate_hz = plan.base.sample_rate_hz,
                         .remount_s = BetweenPositionsSeconds(plan.base, plan.options),
                         .senses = senses,
                         .reverse_s = reverse_s})
     << "\n## Expected accuracy (1-sigma)\n\n"
     << "The bound: " << BoundMeaning({best}) << ".\n\n"
     << "| target | bound | Monte Carlo RMS | RMS/bound [95 %] |\n"
     << "|---|---|---|---|\n";
  for (std::size_t t = 0; t < plan.options.targets.size(); ++t) {
    const PlanTarget& target = plan.options.targets[t];
    md << "| " << target.text << " | " << InUnit(best.bound_si[t], target) << " | ";
    if (t < plan.checks.size()) {
      const TargetCheck& c = plan.checks[t];
      md << InUnit(c.rms_si, target) << " | " << ReadableNumber(c.ratio) << " ["
         << ReadableNumber(c.ratio_low) << ", " << ReadableNumber(c.ratio_high)
         << "] |\n";
    } else {
      md << "- | - |\n";
    }
  }
  md << YieldMarkdown(plan);
  md << "\nThe study of this plan is plan.yaml (`mpcal run plan.yaml --out DIR`, `mpcal "
        "crlb plan.yaml`); positions.csv lists the positions in this order.\n";
  return md.str();
}

std::string PlanPositionsCsv(const Plan& plan) {
  return sim::PositionSetCsv(plan.study.positions.directions,
                             "positions of the plan of study " + plan.base.name + " (" +
                                 plan.result.choices.front().candidate.set_label +
                                 "), in the order visited");
}

}  // namespace mpcal::experiments
