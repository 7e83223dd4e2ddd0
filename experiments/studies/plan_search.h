// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal plan`: the shortest procedure on a rig whose Cramer-Rao bound meets every
// target (plan_target.h), from the bound alone (studies/study_bound.h: what `mpcal
// crlb` prints; for SPM its estimator's covariance, below), confirmed by a Monte Carlo
// run of the chosen study (run_study.h).
// The methods and sets it searches: plan_candidates.h.
//
//
// Time on the rig of n positions of N samples at fs, a change of position of r
// between two (a remount on a turntable, a transition on a fixture or by hand:
// plan_candidates.h BetweenPositionsSeconds), v = 1 sense or 2 (a turntable turning
// both ways at each position, a stop of s between them: plan_candidates.h):
//
//   T = S + n v N / fs + (n - 1) r + n (v - 1) s
//
// (S: the handheld gyroscope's initial static stretch, log.initial_static_s, and r
// its log.motion_s, the move by hand; else S = 0: plan_candidates.h StartSeconds)
// (on a turntable the samples are taken while it turns, so its rotation time is the
// dwell; under drift the bound's model puts r, not s, between the two senses, as
// the study's transition_s does between every two visits). The dwell: under white noise
// the bound falls as 1/sqrt(N), so the least N meeting every target is N_max max_t
// (sigma_t(N_max) / limit_t)^2 rounded up (N_max the longest dwell within max_total_s),
// checked and bisected on the bound. Under drift (a noise that correlates the positions)
// the bound need not fall with N: the octaves N_max, N_max/2, ... 1 are evaluated and the
// least that meets is bisected down to the octave below. The bound is the full-noise one
// (drift included, in the nearest-neighbour order, r as the study's transition_s), with
// the norm methods' full weighting under drift (README, "Drift"); for SPM, which does not
// reach the bound of its faces, its estimator's exact covariance instead
// (studies/sensor_setup.h SensorEstimatorBounds). "The bound" below is that. The
// gyroscope by integration: the bound `mpcal crlb` prints for it (IntegrationBound on
// a noise-free log of the candidate, one log and one information matrix a dwell,
// milliseconds), which does not fall as 1/sqrt(N): bisected on the bound from N_max,
// and not searched for an order (each order is another log; the nearest-neighbour
// one keeps the moves by hand short).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/studies/plan_candidates.h"
#include "experiments/studies/plan_target.h"

namespace mpcal::experiments {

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

// The least dwell of every candidate; the choices that meet every target, by time.
PlanResult SearchPlan(const StudyConfig& base, std::span<const PlanCandidate> candidates,
                      std::span<const PlanTarget> targets, const PlanOptions& options);

// Under drift the visiting order of a choice's positions changes its bound: the swap
// search of estimators/design/order_search.h from the nearest-neighbour order, for
// the least
//
//   f(p) = max_t sigma_t(p) / limit_t      (the worst target's bound over its limit)
//
// then, in the order found, the least dwell again (a lower bound may take fewer
// samples). Without drift the order does not change the bound and nothing is
// searched.
struct PlanOrder {
  bool searched = false;  // the study drifts
  double listed = 0.0;    // f of the nearest-neighbour order, at the chosen dwell
  double found = 0.0;     // f of the searched order, at the same dwell
  int swaps = 0;          // the swaps kept: 0 when no order was better
  bool adopted = false;   // the choice is now in the searched order
};
// The order search of `choice` (replaced by its reordered, re-dwelled self when a
// better order shortens or keeps its time).
PlanOrder SearchPlanOrder(const StudyConfig& base, PlanChoice& choice,
                          std::span<const PlanTarget> targets,
                          const PlanOptions& options);

// The study of a choice: the base with its methods, positions and dwell.
StudyConfig PlanStudy(const StudyConfig& base, const PlanChoice& choice);

// Per target, the largest full-noise bound of its axes in `study` [SI], from the
// rows of the sensors' own estimators (StudyEstimatorRows: the rows `mpcal crlb`
// prints, but SPM's exact covariance for SPM); infinite when one is unobservable.
std::vector<double> TargetBounds(const StudyConfig& study,
                                 std::span<const PlanTarget> targets);

// v and s of T.
struct PlanSenses {
  int senses = 1;  // 1 or 2
  double reverse_s = 0.0;
};
// T above [s], r = between_s, S = start_s.
double PlanTotalSeconds(std::size_t positions, int samples_per_position,
                        double sample_rate_hz, double between_s, PlanSenses senses = {},
                        double start_s = 0.0);

}  // namespace mpcal::experiments
