// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/internal/noise_figures.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estimators/base/number_format.h"

namespace mpcal::experiments {
namespace {

void CsvRow(std::ostringstream& out, const std::string& axis, const char* name,
            const NoiseCoefficient& c, const std::string& unit) {
  out << axis << ',' << name << ',' << FormatNumber(c.value) << ','
      << FormatNumber(c.sigma) << ',' << unit << '\n';
}

// The largest of the axes' coefficient, and whether any axis fitted it.
std::pair<double, bool> Largest(const std::array<AxisNoise, 3>& axes,
                                NoiseCoefficient AllanNoiseFit::*term) {
  double value = 0.0;
  bool fitted = false;
  for (const AxisNoise& a : axes) {
    value = std::max(value, (a.fit.*term).value);
    fitted = fitted || (a.fit.*term).fitted;
  }
  return {value, fitted};
}

}  // namespace

std::string NoiseCsv(const std::array<AxisNoise, 3>& axes, const std::string& unit) {
  std::ostringstream out;
  out << "axis,coefficient,value,sigma,unit\n";
  for (const AxisNoise& a : axes) {
    CsvRow(out, a.axis, "white_noise_N", a.fit.white, unit + "*sqrt(s)");
    CsvRow(out, a.axis, "bias_instability_B", a.fit.instability, unit);
    CsvRow(out, a.axis, "rate_random_walk_K", a.fit.random_walk, unit + "/sqrt(s)");
  }
  return out.str();
}

std::string KalibrImuYaml(const std::array<AxisNoise, 3>& axes, LogSensor sensor,
                          double si_per_unit, double sample_rate_hz,
                          const std::string& made_by) {
  const bool accel = sensor == LogSensor::kAccelerometer;
  const std::string prefix = accel ? "accelerometer" : "gyroscope";
  const auto [white, white_fitted] = Largest(axes, &AllanNoiseFit::white);
  const auto [walk, walk_fitted] = Largest(axes, &AllanNoiseFit::random_walk);
  std::ostringstream out;
  out << "# " << made_by << "\n"
      << "# Kalibr-style IMU noise of the " << prefix
      << " (the largest of its three axes), SI: " << (accel ? "m/s^2" : "rad/s")
      << "/sqrt(Hz) and " << (accel ? "m/s^3" : "rad/s^2")
      << "/sqrt(Hz). The other sensor's keys come from allan on its columns.\n";
  if (!white_fitted) out << "# no white noise term fitted: its density is 0\n";
  if (!walk_fitted) {
    out << "# no rate random walk in the record (too short to see it, or none): 0\n";
  }
  out << prefix << "_noise_density: " << FormatNumber(white * si_per_unit) << "\n"
      << prefix << "_random_walk: " << FormatNumber(walk * si_per_unit) << "\n"
      << "update_rate: " << FormatNumber(sample_rate_hz) << "\n";
  return out.str();
}

std::string CalibrationImuYaml(const CalibrationNoise& noise,
                               const std::string& made_by) {
  const double root_rate = std::sqrt(noise.sample_rate_hz);
  std::ostringstream out;
  out << "# " << made_by << "\n"
      << "# Kalibr-style IMU noise from the calibration's static intervals, SI: white "
         "noise density sigma_per_sample / sqrt(update_rate) (pooled over the three "
         "axes), the random walks in SI per sqrt(s).\n";
  if (noise.accelerometer_sigma) {
    out << "accelerometer_noise_density: "
        << FormatNumber(*noise.accelerometer_sigma / root_rate) << "\n";
    if (!noise.accelerometer_random_walk) {
      out << "# not measured (the fit's --weighting diagonal; --weighting full fits it "
             "in the initial stretch, `mpcal allan` on a long static record): 0\n";
    }
    out << "accelerometer_random_walk: "
        << FormatNumber(noise.accelerometer_random_walk.value_or(0.0)) << "\n";
  }
  if (noise.gyroscope_sigma) {
    out << "gyroscope_noise_density: " << FormatNumber(*noise.gyroscope_sigma / root_rate)
        << "\n"
        << "# not measured by the calibration (`mpcal allan` on a long static record "
           "gives it): 0\n"
        << "gyroscope_random_walk: 0\n";
  }
  out << "update_rate: " << FormatNumber(noise.sample_rate_hz) << "\n";
  return out.str();
}

}  // namespace mpcal::experiments
