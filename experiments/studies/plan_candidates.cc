// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_candidates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/design/design_search.h"
#include "estimators/design/fixture_pose.h"
#include "experiments/config/parameter_labels.h"

namespace mpcal::experiments {
namespace {

using estimators::Method;

void CheckOptions(const PlanOptions& options) {
  if (options.targets.empty()) throw ConfigError("plan: give at least one --target");
  if (options.max_tilt_deg &&
      !(*options.max_tilt_deg > 0.0 && *options.max_tilt_deg <= 180.0)) {
    throw ConfigError("plan: --max-tilt-deg " + NumberText(*options.max_tilt_deg) +
                      " must be in (0, 180]");
  }
  if (!(options.remount_s >= 0.0) || !std::isfinite(options.remount_s)) {
    throw ConfigError("plan: --remount-s " + NumberText(options.remount_s) +
                      " must be >= 0");
  }
  if (options.transition_s &&
      (!(*options.transition_s >= 0.0) || !std::isfinite(*options.transition_s))) {
    throw ConfigError("plan: --transition-s " + NumberText(*options.transition_s) +
                      " must be >= 0");
  }
  if (options.yield_pct && !(*options.yield_pct > 0.0 && *options.yield_pct < 100.0)) {
    throw ConfigError("plan: --yield " + NumberText(*options.yield_pct) +
                      " must be in (0, 100) %");
  }
  if (!(options.max_total_s > 0.0) || !std::isfinite(options.max_total_s)) {
    throw ConfigError("plan: --max-total-s " + NumberText(options.max_total_s) +
                      " must be > 0");
  }
  if (options.max_rate_radps &&
      !(*options.max_rate_radps > 0.0 && std::isfinite(*options.max_rate_radps))) {
    throw ConfigError("plan: --max-rate-dps " +
                      NumberText(RadToDeg(*options.max_rate_radps)) + " must be > 0");
  }
  if (!(options.reverse_s >= 0.0) || !std::isfinite(options.reverse_s)) {
    throw ConfigError("plan: --reverse-s " + NumberText(options.reverse_s) +
                      " must be >= 0");
  }
  if (options.design_starts < 1) throw ConfigError("plan: design starts must be >= 1");
}

// The spec of the targets of one sensor [SI]: the least limit of each parameter.
std::array<std::optional<double>, estimators::kNumParams> TargetSpec(
    std::span<const PlanTarget> targets, sim::SensorKind kind) {
  std::array<std::optional<double>, estimators::kNumParams> spec{};
  for (const PlanTarget& t : targets) {
    if (t.sensor != kind) continue;
    for (const int index : t.indices) {
      auto& limit = spec[static_cast<std::size_t>(index)];
      limit = std::min(limit.value_or(t.limit_si), t.limit_si);
    }
  }
  return spec;
}

bool Targets(std::span<const PlanTarget> targets, sim::SensorKind kind) {
  return std::any_of(targets.begin(), targets.end(),
                     [kind](const PlanTarget& t) { return t.sensor == kind; });
}

// The methods the rig allows for one sensor.
std::vector<Method> RigMethods(PlanRig rig, sim::SensorKind kind) {
  if (kind == sim::SensorKind::kAccelerometer) {
    if (rig == PlanRig::kHandheld) return {Method::kNorm};
    return {Method::kSixPosition, Method::kKnownOrientationLsq, Method::kNorm};
  }
  if (rig == PlanRig::kFixture) return {};
  return {Method::kNorm};  // MMPM, or by hand the integration (kNorm, read by none)
}

bool WithinTilt(const sim::PositionSet& set, std::optional<double> max_tilt_deg) {
  if (!max_tilt_deg) return true;
  return std::all_of(set.directions.begin(), set.directions.end(), [&](const auto& u) {
    const double tilt_deg =
        RadToDeg(std::acos(std::clamp(u.normalized().z(), -1.0, 1.0)));
    return tilt_deg <= *max_tilt_deg + 1e-9;  // 1e-9 deg: acos's rounding
  });
}

// A candidate without methods: its positions as a list in the nearest-neighbour
// order (a list, not the set's name, which stands for the listed order: plan.yaml
// and every bound see the order visited), `label` naming the set in reports.
PlanCandidate InVisitingOrder(const std::string& label,
                              const std::vector<Eigen::Vector3d>& directions) {
  std::vector<Eigen::Vector3d> ordered;
  for (const int k : estimators::NearestNeighbourOrder(directions)) {
    ordered.push_back(directions[k]);
  }
  return {.set_label = label, .methods = {}, .positions = sim::MakePositionSet(ordered)};
}

// The named sets within the tilt limit, and the designs of kPlanDesignCounts for
// the method `design_method` (the norm method or MSPM).
std::vector<PlanCandidate> CandidateSets(const StudyConfig& base, Method design_method,
                                         const PlanOptions& options) {
  std::vector<std::string> names = {"six", "cube14", "cube18", "cube26"};
  for (const int n : kPlanDesignCounts) {
    names.push_back("fibonacci:" + std::to_string(n));
    if (options.max_tilt_deg && *options.max_tilt_deg >= 1.0 &&
        *options.max_tilt_deg < 180.0) {
      names.push_back("cap:" + std::to_string(n) + ":" +
                      std::to_string(static_cast<int>(*options.max_tilt_deg)));
    }
  }
  std::vector<PlanCandidate> sets;
  for (const std::string& name : names) {
    const sim::PositionSet set = sim::MakePositionSet(name);
    if (WithinTilt(set, options.max_tilt_deg)) {
      sets.push_back(InVisitingOrder(name, set.directions));
    }
  }
  const double k = std::abs(base.sensors.front().reference);
  for (const int n : kPlanDesignCounts) {
    // The scale of K and sigma sets the bound, not the ranking (design_scores.h).
    const estimators::DesignProblem problem{.method = design_method,
                                            .criterion = estimators::DesignCriterion::kA,
                                            .count = n,
                                            .K = k,
                                            .sigma = 1e-3 * k,
                                            .samples_per_position = 1,
                                            .truth = {},
                                            .scoring = {},
                                            .max_tilt_deg = options.max_tilt_deg};
    estimators::DesignSearchOptions search;
    search.starts = options.design_starts;
    search.seed = options.design_seed;
    const estimators::DesignSearchResult best =
        estimators::OptimizeDesign(problem, search);
    if (best.scores.criteria) {
      sets.push_back(InVisitingOrder("design:" + std::to_string(n), best.directions));
    }
  }
  return sets;
}

// The norm method's fit needs more positions than parameters (the Gauss-Helmert
// solve's redundancy, kNormFitMinPositions); its bound does not see that.
bool Fits(const PlanCandidate& c) {
  const bool norm =
      std::find(c.methods.begin(), c.methods.end(), Method::kNorm) != c.methods.end();
  return !norm || std::ssize(c.positions.directions) >= estimators::kNormFitMinPositions;
}

// The fastest rate whose readings stay within the full scale FS on every axis
// (plan_candidates.h): min_a (FS - |b_a|) / |row a of T|.
double FullScaleRate(const SensorStudyConfig& gyroscope, double full_scale_radps) {
  const Eigen::Matrix3d T = gyroscope.truth.T();
  double rate = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    rate = std::min(
        rate, (full_scale_radps - std::abs(gyroscope.truth.bias()[a])) / T.row(a).norm());
  }
  if (!(rate > 0.0)) {
    throw ConfigError("plan: the gyroscope's bias reaches log.gyroscope_full_scale_dps " +
                      NumberText(RadToDeg(full_scale_radps)) +
                      ": no turntable rate keeps its readings within it");
  }
  return rate;
}

// The gyroscope's candidates of one set: one sense (unless a site latitude rules it
// out, plan_candidates.h) and both.
void AddSenses(const StudyConfig& base, const PlanOptions& options, PlanCandidate c,
               std::vector<PlanCandidate>& candidates) {
  const SensorStudyConfig& gyroscope = base.sensors.back();
  c.turntable_rate_radps = PlanTurntableRate(base, gyroscope, options);
  if (!gyroscope.rig.latitude_rad) candidates.push_back(c);
  c.both_senses = true;
  candidates.push_back(std::move(c));
}

// The integration's study (plan_candidates.h): the accelerometer by MPM before the
// gyroscope, raw noise, the ideal rig, the move by hand --transition-s long; what the
// integration cannot take is refused here, naming its key, before any search.
void MakeIntegrationStudy(const StudyConfig& study, const PlanOptions& options,
                          StudyConfig& base) {
  if (base.sensors.front().kind != sim::SensorKind::kAccelerometer) {
    const SensorStudyConfig* accelerometer =
        FindSensor(study, sim::SensorKind::kAccelerometer);
    if (accelerometer == nullptr) {
      throw ConfigError(
          "plan: --rig handheld calibrates the gyroscope by integration, "
          "which needs the accelerometer (its calibrated gravity "
          "directions are the reference), and study '" +
          study.name + "' has no accelerometer section");
    }
    base.sensors.insert(base.sensors.begin(), *accelerometer);
    base.sensors.front().spec = {};  // no target: not in the yield
  }
  if (base.log.motion) {
    throw ConfigError(
        "plan: --rig handheld searches the poses, and the study's key "
        "'log.motion' fixes them (a recorded motion): remove it");
  }
  if (!base.log.motions_left_out.empty()) {
    throw ConfigError(
        "plan: --rig handheld searches the poses, and the study's key "
        "'log.motions_left_out' names motions of its own poses: remove it");
  }
  if (options.transition_s) {
    if (!(*options.transition_s > 0.0)) {
      throw ConfigError("plan: --transition-s " + NumberText(*options.transition_s) +
                        " must be > 0 on --rig handheld with a gyroscope target (the "
                        "move by hand is the log's motion)");
    }
    base.log.motion_s = *options.transition_s;
  }
  base.noise_generation = sim::NoiseGeneration::kRaw;
  for (SensorStudyConfig& s : base.sensors) {
    s.rig = {};
    s.weighting = Weighting::kDiagonal;
    s.known_angle = false;
    s.integration = s.kind == sim::SensorKind::kGyroscope;
    if (s.kind == sim::SensorKind::kAccelerometer) s.method = Method::kNorm;
  }
  Validate(base);  // the integration's rules: a population_sd, named by its key
}

}  // namespace

bool IntegratesGyroscope(const StudyConfig& base) {
  return std::any_of(base.sensors.begin(), base.sensors.end(),
                     [](const SensorStudyConfig& s) { return s.integration; });
}

double StartSeconds(const StudyConfig& base) {
  return IntegratesGyroscope(base) ? base.log.initial_static_s : 0.0;
}

int SensesOf(const PlanCandidate& candidate) { return candidate.both_senses ? 2 : 1; }

double PlanTurntableRate(const StudyConfig& base, const SensorStudyConfig& gyroscope,
                         const PlanOptions& options) {
  if (!options.max_rate_radps) return std::abs(gyroscope.reference);
  double rate = *options.max_rate_radps;
  if (base.log.gyroscope_full_scale_radps) {
    rate = std::min(rate, FullScaleRate(gyroscope, *base.log.gyroscope_full_scale_radps));
  }
  if (gyroscope.rig.latitude_rad) {
    rate = std::min(rate, std::nextafter(std::numbers::pi * base.sample_rate_hz, 0.0));
  }
  return rate;
}

std::string_view PlanRigName(PlanRig rig) {
  switch (rig) {
    case PlanRig::kFixture:
      return "fixture";
    case PlanRig::kHandheld:
      return "handheld";
    case PlanRig::kTurntable:
      break;
  }
  return "turntable";
}

bool RemountsBetweenPositions(PlanRig rig) { return rig == PlanRig::kTurntable; }

double BetweenPositionsSeconds(const StudyConfig& base, const PlanOptions& options) {
  if (IntegratesGyroscope(base)) return base.log.motion_s;
  return RemountsBetweenPositions(options.rig) ? options.remount_s
                                               : options.transition_s.value_or(10.0);
}

StudyConfig PlanBaseStudy(const StudyConfig& study, const PlanOptions& options) {
  CheckOptions(options);
  StudyConfig base = study;
  base.variant = MonteCarloStudy{};
  base.navigation.reset();
  base.sensors.clear();
  for (const auto kind : {sim::SensorKind::kAccelerometer, sim::SensorKind::kGyroscope}) {
    if (!Targets(options.targets, kind)) continue;
    const SensorStudyConfig* sensor = FindSensor(study, kind);
    if (sensor == nullptr) {
      throw ConfigError("plan: a target names the " + std::string(SensorName(kind)) +
                        " and study '" + study.name + "' has no " +
                        std::string(SensorName(kind)) + " section");
    }
    base.sensors.push_back(*sensor);
    if (options.yield_pct) base.sensors.back().spec = TargetSpec(options.targets, kind);
  }
  for (SensorStudyConfig& s : base.sensors) s.integration = s.known_angle = false;
  if (options.rig == PlanRig::kHandheld &&
      base.sensors.back().kind == sim::SensorKind::kGyroscope) {
    MakeIntegrationStudy(study, options, base);
  }
  base.transition_s = BetweenPositionsSeconds(base, options);
  return base;
}

std::string NoMethodReason(const StudyConfig& base, const PlanOptions& options) {
  for (const SensorStudyConfig& s : base.sensors) {
    if (!RigMethods(options.rig, s.kind).empty()) continue;
    return "no method of --rig " + std::string(PlanRigName(options.rig)) +
           " calibrates the " + std::string(SensorName(s.kind)) +
           " (MMPM needs --rig turntable)";
  }
  if (options.rig == PlanRig::kTurntable &&
      base.sensors.back().kind == sim::SensorKind::kGyroscope &&
      base.sensors.back().reference == 0.0) {
    return "the study's gyroscope has no turntable_rate_dps for MMPM";
  }
  return "";
}

std::vector<PlanCandidate> PlanCandidates(const StudyConfig& base,
                                          const PlanOptions& options) {
  CheckOptions(options);
  std::vector<PlanCandidate> candidates;
  if (!NoMethodReason(base, options).empty()) return candidates;
  // The accelerometer's methods (or the gyroscope's alone) vary; a gyroscope beside
  // an accelerometer has one method on every rig that has one. SPM takes the norm
  // method's sets (its bound sees only their faces).
  std::vector<PlanCandidate> norm_sets, mspm_sets;
  for (const Method method : RigMethods(options.rig, base.sensors.front().kind)) {
    const bool mspm = method == Method::kKnownOrientationLsq;
    std::vector<PlanCandidate>& sets = mspm ? mspm_sets : norm_sets;
    if (sets.empty()) sets = CandidateSets(base, mspm ? method : Method::kNorm, options);
    for (PlanCandidate c : sets) {
      c.methods = {method};
      if (base.sensors.size() == 2) c.methods.push_back(Method::kNorm);
      if (!Fits(c)) continue;
      if (IntegratesGyroscope(base)) {
        c.integration = true;
        candidates.push_back(std::move(c));
      } else if (base.sensors.back().kind == sim::SensorKind::kGyroscope) {
        AddSenses(base, options, std::move(c), candidates);
      } else {
        candidates.push_back(std::move(c));
      }
    }
  }
  return candidates;
}

}  // namespace mpcal::experiments
