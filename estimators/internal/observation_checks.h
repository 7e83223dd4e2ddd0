// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Preconditions shared by the calibration methods. A violated precondition is a
// failed Estimate (Status::kInvalidInput) with a message naming the position and
// value, never an exception: one bad trial must not stop a study.

#include <optional>
#include <span>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"

namespace mpcal::estimators {

struct ObservationRequirements {
  int min_positions = 1;
  bool need_directions = false;  // SPM, MSPM: every position's direction is known
};

// Empty when K and every observation are usable (finite mean, N >= 1, finite
// sigma > 0, unit direction where required); otherwise the failed Estimate.
std::optional<Estimate> CheckObservations(std::span<const StaticObservation> observations,
                                          double K, const ObservationRequirements& needs);

}  // namespace mpcal::estimators
