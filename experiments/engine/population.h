// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A population of sensors: each trial calibrates a sensor of its own, its nine true
// parameters drawn from the spread of the parts one buys ([Paper, Table 3] gives
// the ADIS16354's), not the one fixed sensor of Table 1.
//
//   xi_t = mean + sd .* z_t,   z_t ~ N(0, I_9)
//
// z_t[j] = PreciseNormals variate j of stream (0, sensor, kPopulationTruth) under
// the key (seed, trial) (sim/normal.h): a new tag, so no other stream's bits
// change, and the same sensors for every method and design of a study seed. Every
// parameter consumes its variate whether drawn or fixed (sd 0), so drawing one
// more parameter leaves the others' draws as they were.

#include <cstdint>

#include "estimators/model/calibration_model.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

// The truth of one trial. The config keeps mean + 8.57 sd (the widest precise
// draw) inside the model's domain, so the result is a valid CalibrationModel.
estimators::ParamVector DrawTruth(const estimators::ParamVector& mean,
                                  const estimators::ParamVector& sd,
                                  sim::SensorKind sensor, std::uint64_t seed,
                                  std::uint64_t trial);

}  // namespace mpcal::experiments
