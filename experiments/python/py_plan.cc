// SPDX-License-Identifier: BSD-3-Clause
// mpcal.plan: the search and check of `mpcal plan` (studies/plan_report.h), its
// texts and its chosen study.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "estimators/base/units.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_yaml.h"
#include "experiments/python/py_common.h"
#include "experiments/python/py_study.h"
#include "experiments/studies/plan_report.h"

namespace mpcal::python {
namespace {

namespace ex = experiments;

// One choice as a dict: methods, set, positions, samples_per_position, total_s, the
// bound of each target in the target's unit, and with a gyroscope its turntable's
// rate [deg/s] and whether it turns both ways.
py::dict ChoiceDict(const ex::Plan& plan, const ex::PlanChoice& choice) {
  py::dict bounds;
  for (std::size_t t = 0; t < plan.options.targets.size(); ++t) {
    const ex::PlanTarget& target = plan.options.targets[t];
    bounds[py::str(target.text)] = choice.bound_si[t] / target.si_per_unit;
  }
  py::dict methods;
  for (std::size_t i = 0; i < plan.base.sensors.size(); ++i) {
    const sim::SensorKind kind = plan.base.sensors[i].kind;
    methods[py::str(std::string(ex::SensorName(kind)))] =
        std::string(ex::ChoiceMethod(plan.base, choice, i));
  }
  const auto& u = choice.candidate.positions.directions;
  py::array_t<double> positions({static_cast<py::ssize_t>(u.size()), py::ssize_t{3}});
  auto x = positions.mutable_unchecked<2>();
  for (std::size_t k = 0; k < u.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis)
      x(static_cast<py::ssize_t>(k), axis) = u[k][axis];
  }
  py::dict d;
  d["methods"] = methods;
  d["set"] = choice.candidate.set_label;
  d["positions"] = positions;
  d["samples_per_position"] = choice.samples_per_position;
  d["total_s"] = choice.total_s;
  d["bounds"] = bounds;
  if (choice.candidate.turntable_rate_radps > 0.0) {
    d["turntable_rate_dps"] = RadToDeg(choice.candidate.turntable_rate_radps);
    d["both_senses"] = choice.candidate.both_senses;
  }
  return d;
}

// A target's Monte Carlo check, in the target's unit.
py::dict CheckDict(const ex::TargetCheck& c, const ex::PlanTarget& target) {
  py::dict check;
  check["rms"] = c.rms_si / target.si_per_unit;
  check["bound"] = c.bound_si / target.si_per_unit;
  check["ratio"] = c.ratio;
  check["ratio_interval"] = py::make_tuple(c.ratio_low, c.ratio_high);
  check["fits"] = c.fits;
  return check;
}

// The targets and the rig of `mpcal plan`'s flags, from the keyword arguments.
ex::PlanOptions OptionsOf(const std::vector<std::string>& targets,
                          const std::string& rig) {
  using R = ex::PlanRig;
  ex::PlanOptions options;
  options.rig =
      ChoiceOf("rig", rig, {R::kTurntable, R::kFixture, R::kHandheld}, ex::PlanRigName);
  for (const std::string& text : targets)
    options.targets.push_back(ex::ParsePlanTarget(text));
  return options;
}

// Each sensor's Monte Carlo yield: within, trials, pct and its exact 95 % interval.
py::dict YieldsDict(const ex::Plan& plan) {
  py::dict yields;
  for (const ex::YieldCheck& y : plan.yields) {
    py::dict d;
    d["within"] = y.within;
    d["trials"] = y.trials;
    d["pct"] = y.yield.pct;
    d["interval"] = py::make_tuple(y.yield.ci_low_pct, y.yield.ci_high_pct);
    yields[py::str(std::string(ex::SensorName(y.sensor)))] = d;
  }
  return yields;
}

struct PyPlan {
  bool reached = false;
  py::object best, study;  // None when not reached
  py::list alternatives;   // the next choices, by time
  py::dict checks, yields, closest, tightened;
  std::string text, markdown, positions_csv, study_yaml;
};

PyPlan Plan(const PyStudy& study, const std::vector<std::string>& targets,
            const std::string& rig, std::optional<double> max_tilt_deg, double remount_s,
            std::optional<double> transition_s, std::optional<double> yield_pct,
            double max_total_s, std::optional<double> max_rate_dps, double reverse_s,
            std::optional<std::int64_t> trials, int threads) {
  ex::PlanOptions options = OptionsOf(targets, rig);
  options.max_tilt_deg = max_tilt_deg;
  options.remount_s = remount_s;
  options.transition_s = transition_s;
  options.yield_pct = yield_pct;
  options.max_total_s = max_total_s;
  if (max_rate_dps) options.max_rate_radps = DegToRad(*max_rate_dps);
  options.reverse_s = reverse_s;
  if (trials && *trials < 0)
    throw ConfigError("plan: trials " + std::to_string(*trials) + " must be >= 0");
  if (threads < 1)
    throw ConfigError("plan: threads " + std::to_string(threads) + " must be >= 1");
  ex::Plan plan;
  {
    py::gil_scoped_release release;
    plan = ex::MakePlan(study.config, options, {.trials = trials, .threads = threads});
  }
  PyPlan out;
  out.reached = plan.reached();
  out.text = ex::PlanText(plan);
  for (std::size_t t = 0; t < options.targets.size(); ++t) {
    const ex::PlanTarget& target = options.targets[t];
    const py::str key(target.text);
    if (!plan.reached()) {
      out.closest[key] = plan.result.closest_si[t] / target.si_per_unit;
      continue;
    }
    if (t < plan.checks.size()) out.checks[key] = CheckDict(plan.checks[t], target);
    out.tightened[py::str(ex::ScaledTarget(target, 0.5).text)] =
        plan.tightened[t] ? py::object(ChoiceDict(plan, *plan.tightened[t])) : py::none();
  }
  out.best = py::none();
  out.study = py::none();
  if (!plan.reached()) return out;
  out.best = ChoiceDict(plan, plan.result.choices.front());
  out.yields = YieldsDict(plan);
  for (std::size_t k = 1; k < plan.result.choices.size(); ++k) {
    out.alternatives.append(ChoiceDict(plan, plan.result.choices[k]));
  }
  out.study = py::cast(PyStudy{.config = plan.study, .source = "mpcal.plan", .path = ""});
  out.markdown = ex::PlanMarkdown(plan);
  out.positions_csv = ex::PlanPositionsCsv(plan);
  out.study_yaml = ex::WriteStudyYaml(plan.study, "the plan of study " + plan.base.name);
  return out;
}

}  // namespace

void BindPlan(py::module_& m) {
  py::class_<PyPlan>(m, "Plan", "The shortest procedure `mpcal plan` finds.")
      .def_readonly("reached", &PyPlan::reached,
                    "Whether a plan within the limits meets every target.")
      .def_readonly("best", &PyPlan::best,
                    "The best choice (None when not reached): a dict of methods (by "
                    "sensor), set, positions (N, 3) in the order visited, "
                    "samples_per_position, total_s and bounds (by target, in its unit).")
      .def_readonly("alternatives", &PyPlan::alternatives,
                    "The other choices meeting every target, by total time.")
      .def_readonly("study", &PyPlan::study,
                    "The best choice's study (mpcal.Study; what plan.yaml holds).")
      .def_readonly("checks", &PyPlan::checks,
                    "By target: the Monte Carlo rms, bound, ratio, ratio_interval (95 %) "
                    "and fits of its worst axis.")
      .def_readonly("yields", &PyPlan::yields,
                    "With yield_pct and a check: by sensor, the Monte Carlo trials "
                    "within every target (within, trials), their share pct and its "
                    "exact 95 % interval (Clopper-Pearson), in %.")
      .def_readonly("closest", &PyPlan::closest,
                    "Not reached: by target, the least bound any plan gets within the "
                    "limits (in its unit).")
      .def_readonly("tightened", &PyPlan::tightened,
                    "By the halved target: the best choice meeting it with the others "
                    "(None: out of reach).")
      .def_readonly("text", &PyPlan::text, "What `mpcal plan` prints.")
      .def_readonly("markdown", &PyPlan::markdown, "plan.md.")
      .def_readonly("positions_csv", &PyPlan::positions_csv, "positions.csv.")
      .def_readonly("study_yaml", &PyPlan::study_yaml, "plan.yaml.");
  m.def("plan", &Plan, py::arg("study"), py::kw_only(), py::arg("targets"),
        py::arg("rig") = "turntable", py::arg("max_tilt_deg") = py::none(),
        py::arg("remount_s") = 10.0, py::arg("transition_s") = py::none(),
        py::arg("yield_pct") = py::none(), py::arg("max_total_s") = 3600.0,
        py::arg("max_rate_dps") = py::none(), py::arg("reverse_s") = 2.0,
        py::arg("trials") = py::none(), py::arg("threads") = 1,
        "The search of `mpcal plan STUDY --target ...`: the least total time on the "
        "rig whose Cramer-Rao bound meets every target (KEY<=VALUE[UNIT], the 1-sigma "
        "error), checked by a Monte Carlo run of `trials` trials (None: 200, or 100 "
        "for a gyroscope by integration, rig='handheld'). remount_s: "
        "--remount-s (a turntable's change of position), transition_s: "
        "--transition-s (a fixture's or a hand's, None: 10 s; by hand with a "
        "gyroscope: the log's motion_s, None: the study's), yield_pct: --yield (each "
        "target "
        "then a limit on every sensor's error, met by this share of the sensors; "
        "the check's yields), max_rate_dps: --max-rate-dps (the gyroscope's turntable "
        "at the fastest rate within it), reverse_s: --reverse-s. Raises ConfigError for "
        "a bad target or argument; a "
        "plan out of reach has reached False.");
}

}  // namespace mpcal::python
