// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Optimal calibration designs: the N directions that minimise the A-criterion or
// maximise the D-criterion of design_scores.h for a method [Pukelsheim2006, Ch. 6],
// on the whole sphere or a cap of it (continuous search), or as the best N-subset of
// a list of reachable orientations (exchange algorithm [Fedorov1972]).
//
// Direction convention (that of Design and of the simulator, x = K u in the sensor
// frame): for an accelerometer u is the specific force at rest, i.e. "up"; u = +z is
// the sensor level with z up, u = -z upside down. For a gyro on a turntable u is the
// table's rotation axis (positive rate) in the sensor frame; u = +z has the sensor's z
// axis along it. The tilt of a position is the angle of u from +z; max_tilt_deg = 90
// is the upper hemisphere, a rig that cannot turn the sensor upside down.
//
// Where the information is evaluated: at `truth`, by default the ideal sensor. The
// design must be chosen before the sensor is known, and for small errors (SF, th
// ~1e-3) the information at the truth differs from the ideal one by O(|xi|), far
// less than the differences between designs.
//
// Objective: phi = ln A (minimised) or -ln det J_s (= -p ln D, minimised) of the
// scaled information, with a constant ridge J_s + r I, r = 1e-9 trace(J_0)/p (J_0
// the scaled information of the first start, or of N average candidates), so that a
// rank-deficient set has a large finite value that a rank gain lowers. For an
// identifiable set it changes phi by ~1e-9 cond(J_s), nothing at the precision the
// designs are compared at; the reported criteria (`scores`) are without it.
// Determinism: single-threaded, random starts from std::mt19937_64(seed) (its output
// is fixed by the standard; no std distribution is used), so the same inputs give
// the same bits. This randomness is part of the algorithm, not study noise.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "estimators/design/design_scores.h"
#include "estimators/model/calibration_model.h"
#include "estimators/solvers/method.h"

namespace mpcal::estimators {

enum class DesignCriterion {
  kA,  // minimise trace(J_s^-1) / p
  kD,  // maximise det(J_s)^(1/p)
};

struct DesignProblem {
  Method method = Method::kNorm;  // kKnownOrientationLsq or kNorm (SPM's is fixed)
  DesignCriterion criterion = DesignCriterion::kA;
  int count = 0;                 // N >= 1 directions to choose
  double K = 0.0;                // reference magnitude [sensor units], > 0
  double sigma = 0.0;            // per-sample noise std [sensor units], > 0
  int samples_per_position = 0;  // >= 1
  CalibrationModel truth;        // where J is evaluated; default the ideal sensor
  DesignScoreOptions scoring;    // parameter scales c (default 1e-3, 1e-3 K, 1e-3)
  // Reachable tilt, the angle of u from +z: in (0, 180] deg; absent = the sphere.
  // SelectDesignSubset skips the candidates beyond it.
  std::optional<double> max_tilt_deg;
};

struct DesignSearchOptions {
  int starts = 32;            // >= 1: continuous: 1 lattice + random; subset: 1
                              // greedy + random subsets
  int max_iterations = 1000;  // >= 1, per start: gradient steps / exchange passes
  // > 0: stop when a step (or the best swap) lowers phi by less. phi is a logarithm,
  // so this is the relative gain of the criterion.
  double tolerance = 1e-10;
  std::uint64_t seed = 1;  // of the random starts
};

struct DesignSearchResult {
  std::vector<Eigen::Vector3d> directions;  // the best set found, unit vectors
  std::vector<int> indices;         // SelectDesignSubset: positions in the candidates
  std::optional<double> criterion;  // its A or D (as asked); absent: not identifiable
  DesignScores scores;              // ScoreDesign of the set at problem.truth
  int iterations = 0;               // steps / accepted exchanges, over all starts
  std::int64_t evaluations = 0;     // criterion values computed, over all starts
  int best_start = 0;               // the start that gave `directions`
};

// Continuous search: multistart projected gradient descent on the product of spheres.
// Start 0 is the Fibonacci lattice of the cap (sim's fibonacci:N / cap:N:DEG), the
// others uniform random points of it. Each iteration takes the Riemannian gradient of
// phi, numerically (central differences, per direction, in its tangent plane), steps
// along it, retracts by normalising and projects onto the cap [Absil2008, Sec. 4.1], with
// a backtracking step (accept a decrease, else halve). Throws std::invalid_argument
// naming the field for a bad problem or options.
DesignSearchResult OptimizeDesign(const DesignProblem& problem,
                                  const DesignSearchOptions& options = {});

// The best `problem.count` distinct members of `candidates` (unit vectors within
// 1e-6): greedy forward selection, then Fedorov exchange (the best swap of a member
// for a non-member per pass, while it lowers phi) [Fedorov1972]; further starts
// from random subsets. Exchange ends in a local optimum (exact subset selection is
// combinatorial); more starts make the global one likelier. Needs count <= the
// reachable candidates; `indices` ascending.
DesignSearchResult SelectDesignSubset(const DesignProblem& problem,
                                      const std::vector<Eigen::Vector3d>& candidates,
                                      const DesignSearchOptions& options = {});

}  // namespace mpcal::estimators
