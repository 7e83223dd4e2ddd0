// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Monte Carlo check the gyroscope trials' tests share: the errors of M trials
// against the bound, parameter by parameter. The RMS of M normal errors has a
// relative sd of 1 / sqrt(2M) and their mean an sd of sigma / sqrt(M); each is held
// to 5 of its sd.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "estimators/gyro/gyro_frame_model.h"

namespace mpcal::experiments {

// Sums of the trials' errors and of their squares, and the check on them.
struct GyroErrorSums {
  estimators::GyroParamVector sum = estimators::GyroParamVector::Zero();
  estimators::GyroParamVector squares = estimators::GyroParamVector::Zero();
  int trials = 0;

  void Add(const estimators::GyroParamVector& error) {
    sum += error;
    squares += error.cwiseProduct(error);
    ++trials;
  }
};

inline void ExpectSpreadAtTheBound(const GyroErrorSums& e,
                                   const estimators::GyroParamMatrix& bound) {
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    const double sigma = std::sqrt(bound(j, j));
    const double rms = std::sqrt(e.squares[j] / e.trials);
    std::printf("%-8s bound %.3g rms %.3g ratio %.3f\n",
                std::string(estimators::GyroParamName(j)).c_str(), sigma, rms,
                rms / sigma);
    EXPECT_NEAR(rms / sigma, 1.0, 5.0 / std::sqrt(2.0 * e.trials))
        << estimators::GyroParamName(j);
    EXPECT_LT(std::abs(e.sum[j] / e.trials), 5.0 * sigma / std::sqrt(e.trials))
        << estimators::GyroParamName(j);
  }
}

}  // namespace mpcal::experiments
