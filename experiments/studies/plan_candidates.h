// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What `mpcal plan` searches (plan_search.h): the options of a plan, and every
// method and set of positions the rig allows for the sensors the targets name.
//
// Methods by rig (the sensors the targets name; each plan calibrates only those):
//   turntable  accelerometer SPM, MSPM or MPM; gyroscope MMPM (its rate and senses
//              below)
//   fixture    accelerometer SPM, MSPM or MPM; no gyroscope method
//   handheld   accelerometer MPM; the gyroscope by integration (below)
// Candidates whose design leaves a parameter of a method unobservable (targeted or
// not: a run refuses them) are left out. Position sets: six, cube14, cube18, cube26,
// fibonacci:N, with a tilt limit cap:N:DEG, and the design search's best N
// (estimators/design/design_search.h, the A-criterion for the accelerometer's method) for
// N in kPlanDesignCounts; every set in the nearest-neighbour visiting order
// (estimators/design/fixture_pose.h), and only sets within the tilt limit.
//
// The turntable's rate K (PlanTurntableRate). The norm condition's information is
// J = S M S, S = diag(K I, I, K I) over (SF, b, th) (bound/crlb.cc), M free of K, also
// under drift (the noise is in the sensor's units, whatever the rate): the bounds of
// the scale factors and angles fall as 1/K, the biases' stay. A faster table never
// needs more samples, and no rig error outside the bound grows with K either (a rate
// error or jitter is relative: a scale-factor error of its own size at any K; the
// axial Earth rate's, W sin(lat) / K, falls). So the plan takes the fastest rate
// allowed: --max-rate-dps, kept within the gyroscope's full scale when the study's
// log has one (every axis's reading |(T K u)_a + b_a| <= FS for every u:
// K <= min_a (FS - |b_a|) / |row a of T|) and, with a site latitude, below half a turn
// per sample (the rig's model, |K| < pi fs). Without --max-rate-dps: the study's rate.
//
// The gyroscope by integration (gyroscope.method: integration): each trial a whole
// log of the positions, the first held for log.initial_static_s, then moved by hand
// to the next within log.motion_s (the `log` section's wobble and twist), the
// rotations of the moves integrated against the accelerometer's calibrated gravity
// directions (experiments/engine/integration_trial.h). So the plan's study of a
// handheld gyroscope keeps the accelerometer (by MPM, targeted or not), raw noise
// and the ideal rig (a log has none), as the integration's rules ask
// (config/study_rules.cc); the move by hand is the change of position: its time,
// --transition-s, replaces log.motion_s (absent: the study's log.motion_s).
//
// The senses: each position turning +K, or turning +K and then -K (the gyroscope's
// rig.both_directions), N samples each with a stop of --reverse-s between. Both are
// searched; with a site latitude, both senses only: one sense leaves the axial Earth
// rate in every scale factor (W sin(lat) / K), an error the bound does not see.

#include <cstdint>
#include <optional>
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
  double remount_s = 10.0;             // >= 0: the sensor taken out and mounted again
  // >= 0: the fixture turned, the sensor in it, or the sensor turned by hand (> 0
  // with a handheld gyroscope: the log's motion_s); absent: 10 s, or with a
  // handheld gyroscope the study's log.motion_s.
  std::optional<double> transition_s;
  double max_total_s = 3600.0;  // > 0
  // (0, 100): the share of sensors [%] that must meet every target of their kind
  // (plan_target.h SigmaTargets); absent: each target limits the 1-sigma error.
  std::optional<double> yield_pct;
  // > 0 [rad/s]: the fastest the turntable turns (PlanTurntableRate); absent: the
  // study's turntable_rate_dps.
  std::optional<double> max_rate_radps;
  double reverse_s = 2.0;  // >= 0: the table stopped and turning the other way
  int design_starts = 8;   // of each design search
  std::uint64_t design_seed = 1;
};

// One way to take the data: a method per sensor of the plan's study and a set of
// positions in the order visited.
struct PlanCandidate {
  std::string set_label;                    // "cube26", "design:14", "cap:12:90"
  std::vector<estimators::Method> methods;  // per sensor of the plan's base study
  sim::PositionSet positions;               // in the visiting order
  // The gyroscope's turntable: its rate [rad/s] (0 without a gyroscope) and whether
  // each position is visited turning both ways.
  double turntable_rate_radps = 0.0;
  bool both_senses = false;
  // The gyroscope by integration of a handheld log (its method kNorm, read by none).
  bool integration = false;
};

// The visits of each position: 2 turning both ways, else 1.
int SensesOf(const PlanCandidate& candidate);

// How the rig goes from one position to the next:
//   turntable  a remount: a rate table has one axis, so the sensor (in its cube or
//              bracket) is taken off, turned to the next face, edge or corner and
//              clamped again
//   fixture    a transition: the two-axis fixture's roll and pitch reach every
//              direction (estimators/design/fixture_pose.h), the sensor stays in it
//   handheld   a transition: the sensor is turned by hand to the next pose
// Whether a change of position on `rig` is a remount.
bool RemountsBetweenPositions(PlanRig rig);
// The time of one change of position [s] of a plan's base study (PlanBaseStudy):
// remount_s or transition_s by the rule, and with a handheld gyroscope the log's
// motion_s (the move the integration integrates).
double BetweenPositionsSeconds(const StudyConfig& base, const PlanOptions& options);
// The time on the rig before the first dwell [s]: log.initial_static_s with a
// handheld gyroscope (the log's first rest, where the integration sees the bias),
// else 0.
double StartSeconds(const StudyConfig& base);
// Whether the gyroscope of a plan's base study is calibrated by integration.
bool IntegratesGyroscope(const StudyConfig& base);

// `study` reduced to what a plan runs: a monte_carlo study (of any kind's design
// point) of the sensors the targets name, without a navigation section, transition_s
// the time between positions (BetweenPositionsSeconds), and with a yield each
// sensor's spec the targets' limits (and only those), so that its run counts the
// sensors within every target; with a handheld gyroscope the integration's study
// (above). Throws ConfigError for options out of range, a target whose sensor the
// study lacks, and a handheld gyroscope the integration cannot take (no accelerometer
// section, a recorded log.motion or log.motions_left_out, which fix the poses, a
// gyroscope.population_sd).
StudyConfig PlanBaseStudy(const StudyConfig& study, const PlanOptions& options);

// The gyroscope's rate of a plan on the turntable [rad/s] (the rule above); the
// study's gyroscope `gyroscope`. Throws ConfigError when the gyroscope's bias alone
// reaches its full scale.
double PlanTurntableRate(const StudyConfig& base, const SensorStudyConfig& gyroscope,
                         const PlanOptions& options);

// Every candidate the rig allows for the targets' sensors (the design searches
// run here), the gyroscope's at PlanTurntableRate in each sense it may take. Empty
// when the rig has no method for a targeted sensor.
std::vector<PlanCandidate> PlanCandidates(const StudyConfig& base,
                                          const PlanOptions& options);
// Why the rig has no candidates ("" when it has some).
std::string NoMethodReason(const StudyConfig& base, const PlanOptions& options);

}  // namespace mpcal::experiments
