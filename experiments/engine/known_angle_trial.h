// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One trial of the gyroscope's calibration by turns of known angle [Ferraris1995] as
// the Monte Carlo runs it, and the bound it is measured against: the unit the
// engine's `known_angle` method is built from.
//
// A trial: the six-face session's log with this trial's noise (sim::GenerateLog
// with known_angle_turns: the motion and the sample times are keyed by the seed
// alone, so every trial is the same design; the noise by (seed, trial)), its rests
// and turns from the generator's segments (the truth of where they are, as
// aggregate mode knows its positions), then the fit of estimators/gyro/known_angle.h:
//
//   rest k   sim::RestRanges(log)[k]: its mean m_k                         (REST)
//   turn i   a kTurn segment [b, e) widened to [b - 1, e + 1): from the last sample
//            of the rest before to the first of the rest after, so that its rate
//            starts and ends at 0; axis c and signed angle theta from the
//            segment's theta e_c, the angle the fixture turns by          (ROT)
//
// The samples at a turn's two ends are also in the rests beside it: two of the N_k
// samples of a rest, each with trapezoid weight h/2, so the rests' and the turns'
// errors correlate by O(1/N_k); the fit and the bound take them as independent, as
// calibrate does on a log.
//
// The bound: KnownAngleBound on the design's noise-free log at the truth (the
// gyroscope's paper parameters and its frame rotation rho, which the method
// estimates: the fixture's frame is the accelerometer's, with no mounting
// rotation), with the white sigma of the gyroscope's noise: the Cramer-Rao bound of
// the 12 under white noise. Drift and quantization are in the trials but not in
// the bound (as for the other methods); so is the trapezoid's discretisation error
// (segment_integral.h, (E)), below the integral's noise at the logs' rates.
//
// Cost: the whole log is generated (raw), O(samples) time and memory per trial; the
// log's vectors and the turns' copies are allocated per trial, as the integration
// method's (integration_trial.h).

#include <cstdint>

#include "estimators/gyro/gyro_integration.h"
#include "sim/log_generator.h"

namespace mpcal::experiments {

struct KnownAngleDesign {
  // Both sensors (the gyroscope's white sigma > 0), the poses, the motion and the
  // turns (known_angle_turns set).
  sim::LogOptions log;
};

// Throws what sim::GenerateLog throws, and std::invalid_argument when the design
// has no turns, a mounting rotation or a gyroscope's noise without a white sigma.
estimators::GyroEstimate RunKnownAngleTrial(const KnownAngleDesign& design,
                                            std::uint64_t seed, std::uint64_t trial);

// The bound of the 12 for the design's log of `seed`. Throws as RunKnownAngleTrial.
estimators::GyroParamMatrix KnownAngleTrialBound(const KnownAngleDesign& design,
                                                 std::uint64_t seed);

}  // namespace mpcal::experiments
