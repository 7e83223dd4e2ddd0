// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What one sensor of a study is made of: the generator and estimator the Monte Carlo
// runs, the design the bound is computed for, and the design's scores.

#include <string>
#include <vector>

#include "estimators/bound/crlb.h"
#include "experiments/config/study_config.h"
#include "experiments/engine/integration_trial.h"
#include "experiments/engine/monte_carlo.h"
#include "experiments/output/summary.h"

namespace mpcal::experiments {

// The generator and estimator of each sensor of the study.
std::vector<SensorSetup> MakeSensorSetups(const StudyConfig& config);

// The accelerometer's mounting rotation is simulate-log's only: the positions'
// generator of run and crlb does not turn the known directions by it. Throws
// ConfigError naming the key when it is not zero.
void RequireNoMountingRotation(const StudyConfig& config);

// The scenarios of the study's `navigation` section (null without one):
// "stationary" (level, at rest, no turn) and "moving" (the section's speed, turn
// and mount), both under the accelerometer's gravity.
std::shared_ptr<const NavigationPlan> NavigationPlanOf(const StudyConfig& config);

// The design one sensor of a study sees: the nominal directions of its visits
// (sim::NominalDirections), |reference|, the white sigma and N, or with positions
// that carry their own counts N_i of every visit (sim::VisitSampleCounts).
estimators::Design SensorDesign(const StudyConfig& config,
                                const SensorStudyConfig& sensor);
// The bound of one sensor of a study (its method and SensorDesign), for white
// noise and the ideal rig: the rig's errors are not in it. The gyroscope by
// integration or by known angles: the paper's nine of IntegrationBound or
// KnownAngleTrialBound (its marginal bound; the information is the inverse of that
// block).
// ConfigError naming the key when the gyroscope's integration cannot be computed
// for the study: poses that do not determine the accelerometer (which it calibrates
// on them first), rotations that do not determine the gyroscope, a log the study's
// log keys do not allow (known angles: poses without one along each of the
// fixture's axes).
estimators::Crlb SensorCrlb(const StudyConfig& config, const SensorStudyConfig& sensor);
// The parameters the bound's method estimates and leaves unobservable,
// space-separated ("" when none).
std::string UnobservableNames(const estimators::Crlb& bound);

// Both bounds of one sensor (output/summary.h): SensorCrlb, and the bound of
// SensorDesign with the covariance of the position means under the sensor's whole
// noise model (sim::PositionMeanCovariance) when the noise correlates the positions
// (the white bound itself when it does not). The rig's errors are in neither. The
// gyroscope by integration or by known angles: its white bound twice, and the frame
// rotation's.
SensorBounds SensorBoundsOf(const StudyConfig& config, const SensorStudyConfig& sensor);
// The spread of the sensor's own estimator, white and under the whole noise model:
// SensorBoundsOf, which the efficient methods (MSPM, MPM, MMPM) reach, but for SPM its
// estimator's exact covariance (estimators/bound/six_position_covariance.h), which
// the bound of its faces understates (the bias: by sqrt(3) on the six faces). What
// `mpcal plan` scores a plan by; `mpcal crlb` and a run's report keep the bound.
SensorBounds SensorEstimatorBounds(const StudyConfig& config,
                                   const SensorStudyConfig& sensor);

CriteriaRow BuildCriteriaRow(const StudyConfig& config, const SensorStudyConfig& sensor,
                             std::string position_set);

}  // namespace mpcal::experiments
