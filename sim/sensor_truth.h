#pragma once
// The synthetic sensor: the true calibration parameters and the noise processes.

#include <cstdint>

#include "estimators/calibration_model.h"

namespace mpcal::sim {

enum class SensorKind : std::uint32_t { kAccelerometer = 0, kGyroscope = 1 };

// Noise of each axis, in sensor units (SI). White noise only for now; bias
// instability (Gauss-Markov), rate random walk, quantization and turn-on bias
// join here as further members, each zero (off) by default.
struct NoiseModel {
  double white_sigma = 0.0;  // per-sample standard deviation, >= 0
};

struct SensorTruth {
  estimators::CalibrationModel model;
  NoiseModel noise;
};

}  // namespace mpcal::sim
