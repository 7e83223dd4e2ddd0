// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The noise figures `mpcal allan` writes beside allan.csv: noise.csv, each axis's
// white noise N, bias instability B and rate random walk K with +-1 sigma
// (logs/allan_fit.h), and imu.yaml, the four noise keys and the rate a camera-IMU
// calibrator reads (Kalibr's imu.yaml), in SI for the sensor analysed:
//
//   accelerometer_noise_density  N  [m/s^2/sqrt(Hz)]   accelerometer_random_walk  K
//   gyroscope_noise_density      N  [rad/s/sqrt(Hz)]   gyroscope_random_walk      K
//   update_rate                  fs [Hz]                                [m/s^3/sqrt(Hz),
//                                                                        rad/s^2/sqrt(Hz)]
//
// One number per sensor: the largest of the three axes (the noisiest axis bounds the
// others in a filter's model). A term the fit left out is 0, said in a comment.

#include <array>
#include <optional>
#include <string>

#include "experiments/calibration/log_units.h"
#include "experiments/logs/allan_fit.h"

namespace mpcal::experiments {

struct AxisNoise {
  std::string axis;  // x, y, z
  AllanNoiseFit fit;
};

// noise.csv: axis,coefficient,value,sigma,unit (N in unit*sqrt(s), B in unit, K in
// unit/sqrt(s)).
std::string NoiseCsv(const std::array<AxisNoise, 3>& axes, const std::string& unit);

// imu.yaml for `sensor`, the coefficients times si_per_unit (SI per the series' unit).
std::string KalibrImuYaml(const std::array<AxisNoise, 3>& axes, LogSensor sensor,
                          double si_per_unit, double sample_rate_hz,
                          const std::string& made_by);

// What a calibration measured of the noise (calibrate's imu.yaml): the white noise
// per sample pooled over its static intervals [SI], the accelerometer's random walk
// of a full-weight fit [SI / sqrt(s)], and the log's mean rate [Hz].
struct CalibrationNoise {
  std::optional<double> accelerometer_sigma, accelerometer_random_walk, gyroscope_sigma;
  double sample_rate_hz = 0.0;
};

// imu.yaml of a calibration: the same keys, the densities N = sigma_d / sqrt(fs)
// (sigma_d = N sqrt(fs), the convention of sim/sensor_truth.h and Kalibr's), each
// the three axes' pooled value; a random walk it did not measure is 0 with a
// comment pointing to `mpcal allan` on a long static record. Keys of a sensor not
// calibrated are left out.
std::string CalibrationImuYaml(const CalibrationNoise& noise, const std::string& made_by);

}  // namespace mpcal::experiments
