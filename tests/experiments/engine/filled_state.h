// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A study's state with every field of its field list holding something, filled only
// through Add (never through the list): a round trip through a format that gives
// it back with == (every member) shows that the list names every member too.

#include <cmath>
#include <random>

#include "experiments/engine/accumulator.h"

namespace mpcal::experiments::testing {

// 1100 trials of two sensors (past the sketch's exact capacity: its histogram form),
// every seventh fit of sensor 1 failed, a spec on two parameters, the frame rotation
// of sensor 1; three navigation cells: one of every trial (a histogram), one of ten,
// one empty.
inline StudyAccumulator FilledState() {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);  // test data only
  SpecLimits spec{};
  spec[0] = 1e-3;
  spec[5] = 2e-3;
  const estimators::ParamVector truth = estimators::ParamVector::Constant(0.5);
  StudyAccumulator a;
  a.navigation.resize(3);
  for (int trial = 0; trial < 1100; ++trial) {
    for (std::size_t s = 0; s < 2; ++s) {
      estimators::Estimate e;
      e.status = s == 1 && trial % 7 == 3 ? estimators::Status::kDiverged
                                          : estimators::Status::kConverged;
      e.iterations = 1 + trial % 35;
      for (int j = 0; j < estimators::kNumParams; ++j) e.xi[j] = 0.5 + 1e-3 * z(rng);
      a.sensors[s].Add(e, truth, spec);
      if (s == 1 && e.ok()) {
        a.sensors[s].AddFrameRotation(Eigen::Vector3d(z(rng), z(rng), z(rng)) * 1e-3);
      }
    }
    a.navigation[0].Add(std::abs(z(rng)));
    if (trial < 10) a.navigation[1].Add(std::abs(z(rng)) / 3.0);
    ++a.trials;
  }
  return a;
}

}  // namespace mpcal::experiments::testing
