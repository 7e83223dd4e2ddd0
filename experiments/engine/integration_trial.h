// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One trial of the gyroscope's calibration by integration as the Monte Carlo runs
// it, and the bound it is measured against: the unit the engine's `integration`
// method is built from.
//
// A trial: the log of the design's motion with this trial's noise
// (sim::GenerateLog: the motion and the sample times are keyed by the seed alone,
// so every trial is the same design; the noise by (seed, trial)), its rests from
// the generator's segments (sim::RestRanges: the truth of where the poses are, as
// aggregate mode knows its positions), the accelerometer by MPM on their means
// (white sigma of its noise model), then the gyroscope by integration
// (estimators/gyro/gyro_integration.h) with the accelerometer's estimate.
//
// The bound: the information of the same residuals on the design's noise-free log
// at the truth (estimators::IntegrationInformation), with the white sigmas of the
// two noise models: the Cramer-Rao bound of the 12 under white noise. Drift and
// quantization are in the trials but not in the bound (as for the other methods).
//
// With a recorded motion (IntegrationDesign::motion) the motion and the sample times
// are the file's, the same in every trial, and only the noise is drawn.
//
// Cost: the whole log is generated (raw), O(samples) time and memory per trial;
// the log's vectors are allocated per trial.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "estimators/gyro/gyro_integration.h"
#include "estimators/model/estimate.h"
#include "sim/log_generator.h"

namespace mpcal::experiments {

struct IntegrationDesign {
  sim::LogOptions log;  // both sensors (white sigma > 0), the poses, the motion
  estimators::IntegrationOptions options;
  // A recorded motion in place of the generated one (a study's `log.motion`): each
  // trial's readings are sim::SimulateMotionReadings on it, its rests the poses.
  std::shared_ptr<const sim::RecordedMotion> motion;
  // The motions the fit leaves out (0-based, ascending; a study's
  // `log.motions_left_out`): estimators::GyroMotion::left_out.
  std::vector<int> motions_left_out;
};

struct IntegrationTrialResult {
  estimators::Estimate accelerometer;  // MPM
  estimators::GyroEstimate gyroscope;  // not run when the accelerometer failed
};

// Throws what sim::GenerateLog throws, std::invalid_argument when either sensor's
// noise has no white sigma, and what the integration's validation throws for a
// design it cannot fit (too few rests).
IntegrationTrialResult RunIntegrationTrial(const IntegrationDesign& design,
                                           std::uint64_t seed, std::uint64_t trial);

// What IntegrationBound throws when the rotations of the design's motion do not
// determine the gyroscope's 12 parameters (the information is singular).
class UndeterminedIntegration : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The inverse information of the 12 (their bound) for the design's motion of
// `seed`. Throws as RunIntegrationTrial, and UndeterminedIntegration.
estimators::GyroParamMatrix IntegrationBound(const IntegrationDesign& design,
                                             std::uint64_t seed);

}  // namespace mpcal::experiments
