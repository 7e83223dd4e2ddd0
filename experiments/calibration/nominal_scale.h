// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The nominal scale of an accelerometer log in raw counts when the user gives none:
// the static intervals are found in counts (the detector compares each axis with its
// own initial variance, so its units do not matter), and the sphere through their
// mean readings (estimators/solvers/sphere_fit.h) has radius R ~ (1 + SF) S K, the mean
// SF of the three axes aside. S = R / K counts per m/s^2 is then the scale the fit is
// relative to: its SF are small departures from S, the correction x = M (l - o) is
// the same as with any other S (T absorbs it), and calibration.json says S was
// estimated. A gyroscope's turntable segments are found by their rate, which needs
// the scale first: it is not estimated.

#include <string>

#include "estimators/base/config_error.h"
#include "experiments/logs/static_intervals.h"

namespace mpcal::experiments {

struct EstimatedNominalScale {
  double counts_per_mps2 = 0.0;  // S = R / K
  double radius_counts = 0.0;    // R
  int intervals = 0;             // the static intervals the sphere went through
};

// From the static intervals of the log in counts (the calibration's own detection
// at its strictest threshold multiplier: the used ones) and local gravity K
// [m/s^2]. Throws ConfigError (naming --nominal-scale) when the intervals do not
// determine a sphere: fewer than four, or all on one plane.
EstimatedNominalScale EstimateNominalScale(const std::vector<LogInterval>& intervals,
                                           double gravity_mps2,
                                           const std::string& source);

}  // namespace mpcal::experiments
