// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal plan`: the shortest procedure on a rig whose Cramer-Rao bound meets every
// target (plan_target.h), from the bound alone (studies/study_bound.h: what `mpcal
// crlb` prints), confirmed by a Monte Carlo run of the chosen study (run_study.h).
//
// Methods by rig (the sensors the targets name; each plan calibrates only those):
//   turntable  accelerometer SPM, MSPM or MPM; gyroscope MMPM (its rate and sense
//              the study's turntable_rate_dps)
//   fixture    accelerometer SPM, MSPM or MPM; no gyroscope method
//   handheld   accelerometer MPM; the gyroscope by integration is not searched
// Candidates whose design leaves a parameter of a method unobservable (targeted or
// not: a run refuses them) are left out. Position sets: six, cube14, cube18, cube26,
// fibonacci:N, with a tilt limit cap:N:DEG, and the design search's best N
// (estimators/design/design_search.h, the A-criterion for the accelerometer's method) for
// N in kPlanDesignCounts; every set in the nearest-neighbour visiting order
// (estimators/design/fixture_pose.h), and only sets within the tilt limit.
//
// Time on the rig of n positions of N samples at fs, a remount of r between two:
//
//   T = n N / fs + (n - 1) r
//
// (on a turntable the samples are taken while it turns, so its rotation time is the
// dwell). The dwell: under white noise the bound falls as 1/sqrt(N), so the least N
// meeting every target is N_max max_t (sigma_t(N_max) / limit_t)^2 rounded up (N_max
// the longest dwell within max_total_s), checked and bisected on the bound. Under
// drift (a noise that correlates the positions) the bound need not fall with N: the
// octaves N_max, N_max/2, ... 1 are evaluated and the least that meets is bisected
// down to the octave below. The bound is the full-noise one (drift included, in the
// nearest-neighbour order, a remount of r as the study's transition_s), with the
// norm methods' full weighting under drift (README, "Drift").

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/solvers/method.h"
#include "experiments/config/study_config.h"
#include "experiments/studies/plan_target.h"
#include "sim/position_set.h"

namespace mpcal::experiments {

enum class PlanRig { kTurntable, kFixture, kHandheld };
// "turntable", "fixture", "handheld".
std::string_view PlanRigName(PlanRig rig);

// The sizes of the designs (and of the Fibonacci sets) searched: from 10, the
// fewest the norm method fits (more positions than its nine parameters).
inline constexpr int kPlanDesignCounts[] = {10, 12, 14, 18, 26};

struct PlanOptions {
  std::vector<PlanTarget> targets;  // at least one
  PlanRig rig = PlanRig::kTurntable;
  std::optional<double> max_tilt_deg;  // (0, 180]; absent: the whole sphere
  double remount_s = 10.0;             // >= 0
  double max_total_s = 3600.0;         // > 0
  int design_starts = 8;               // of each design search
  std::uint64_t design_seed = 1;
};

// One way to take the data: a method per sensor of the plan's study and a set of
// positions in the order visited.
struct PlanCandidate {
  std::string set_label;                    // "cube26", "design:14", "cap:12:90"
  std::vector<estimators::Method> methods;  // per sensor of the plan's base study
  sim::PositionSet positions;               // in the visiting order
};

// A candidate at its least dwell.
struct PlanChoice {
  PlanCandidate candidate;
  int samples_per_position = 0;
  double total_s = 0.0;
  std::vector<double> bound_si;  // per target: the largest bound of its axes
};

struct PlanResult {
  std::vector<PlanChoice> choices;  // meeting every target, by total time
  // With no choice: per target, the least bound any candidate reaches within
  // max_total_s [SI] (infinite when none observes it).
  std::vector<double> closest_si;
  int candidates = 0;
};

// `study` reduced to what a plan runs: a monte_carlo study (of any kind's design
// point) of the sensors the targets name, without a navigation section, transition_s
// the remount time. Throws ConfigError for options out of range and a target whose
// sensor the study lacks.
StudyConfig PlanBaseStudy(const StudyConfig& study, const PlanOptions& options);

// Every candidate the rig allows for the targets' sensors (the design searches
// run here). Empty when the rig has no method for a targeted sensor.
std::vector<PlanCandidate> PlanCandidates(const StudyConfig& base,
                                          const PlanOptions& options);
// Why the rig has no candidates ("" when it has some).
std::string NoMethodReason(const StudyConfig& base, const PlanOptions& options);

// The least dwell of every candidate; the choices that meet every target, by time.
PlanResult SearchPlan(const StudyConfig& base, std::span<const PlanCandidate> candidates,
                      std::span<const PlanTarget> targets, const PlanOptions& options);

// The study of a choice: the base with its methods, positions and dwell.
StudyConfig PlanStudy(const StudyConfig& base, const PlanChoice& choice);

// Per target, the largest full-noise bound of its axes in `study` [SI], from the
// rows `mpcal crlb` prints (StudyCrlbRows); infinite when one is unobservable.
std::vector<double> TargetBounds(const StudyConfig& study,
                                 std::span<const PlanTarget> targets);

// T above [s].
double PlanTotalSeconds(std::size_t positions, int samples_per_position,
                        double sample_rate_hz, double remount_s);

}  // namespace mpcal::experiments
