// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A target of `mpcal plan`: the largest acceptable 1-sigma (RMS) error of a
// parameter, for one axis or for each of the three, as a person writes it:
//
//   KEY<=VALUE[UNIT]      accelerometer.nonorthogonality<=0.01deg
//                         accelerometer.scale_factor.x<=50ppm
//                         gyroscope.bias<=0.005dps
//
// KEY is SENSOR.PARAMETER[.AXIS] with the names of parameter_labels.h (sensor
// accelerometer | gyroscope; scale_factor x y z, bias x y z, nonorthogonality yz zy
// zx); without AXIS every axis must meet the target. The units (estimators/base/
// units.h), by parameter:
//   scale_factor       ppm, %, or none (a plain number)
//   bias               accelerometer: mg, ug, g, mps2 (m/s^2); gyroscope: dps
//                      (deg/s), dph (deg/h), rps (rad/s)
//   nonorthogonality   deg, arcsec, mrad, rad

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/sensor_truth.h"

namespace mpcal::experiments {

struct PlanTarget {
  std::string text;  // as given, for messages and reports
  sim::SensorKind sensor = sim::SensorKind::kAccelerometer;
  std::vector<int> indices;  // the parameters of xi it limits (0..8), one or three
  double limit_si = 0.0;     // > 0 [SI]
  double value = 0.0;        // the limit in `unit`, as given
  std::string unit;          // as given ("" for a plain scale factor)
  double si_per_unit = 1.0;  // SI value of one `unit`

  // "accelerometer.bias" or "accelerometer.bias.x": the key as given.
  std::string key;
};

// Reads one target. Throws ConfigError naming the text: no "<=", an unknown key
// (with the nearest known one), a value that is not a positive number, a unit that
// the parameter does not take (listing those it takes).
PlanTarget ParsePlanTarget(std::string_view text);

// The target with its limit multiplied by `factor` (> 0): the same key and unit.
PlanTarget ScaledTarget(const PlanTarget& target, double factor);

// The 1-sigma limits that make a share Y of the sensors meet every target of their
// kind, each target then a limit L on a sensor's |estimate - true| (a spec):
//
//   sigma_i <= L_i / z_s,   z_s = Phi^-1((1 + Y^(1/m_s)) / 2)
//
//   m_s   the parameters of sensor s the targets limit (each counted once)
//   Phi   the standard normal distribution function
// Each limited parameter then misses with the same probability, P(|e_i| <= L_i) >=
// Y^(1/m_s), and by Sidak's inequality [Sidak1967] the errors of zero-mean jointly
// normal estimates (at the bound) all meet with P >= prod_i P(|e_i| <= L_i) >= Y
// whatever their correlation. Without a yield: the targets as given (each a 1-sigma
// limit). yield_pct in (0, 100).
std::vector<PlanTarget> SigmaTargets(std::span<const PlanTarget> targets,
                                     std::optional<double> yield_pct);

}  // namespace mpcal::experiments
