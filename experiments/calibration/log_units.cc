// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/log_units.h"

#include <cmath>
#include <stdexcept>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

struct UnitRow {
  LogUnit unit;
  std::string_view name;
  double si;  // 0 for counts
  bool accelerometer, gyroscope;
};
constexpr UnitRow kUnits[] = {
    {LogUnit::kCounts, "counts", 0.0, true, true},
    {LogUnit::kMps2, "mps2", 1.0, true, false},
    {LogUnit::kG, "g", kStandardGravityMps2, true, false},
    {LogUnit::kMg, "mg", 1e-3 * kStandardGravityMps2, true, false},
    {LogUnit::kDps, "dps", kRadPerDeg, false, true},
    {LogUnit::kRps, "rps", 1.0, false, true},
};

const UnitRow& Row(LogUnit unit) {
  for (const UnitRow& r : kUnits) {
    if (r.unit == unit) return r;
  }
  throw std::invalid_argument("LogUnit: unknown unit");
}

// The unit a nominal scale is per when none is given.
LogUnit DefaultNominalUnit(LogSensor sensor) {
  return sensor == LogSensor::kAccelerometer ? LogUnit::kMps2 : LogUnit::kDps;
}

// The SI value of one unit (counts: none, std::invalid_argument).
double SiPerUnit(LogUnit unit) {
  if (unit == LogUnit::kCounts) {
    throw std::invalid_argument("SiPerUnit: counts have no SI value of their own");
  }
  return Row(unit).si;
}

// Whether `unit` measures what `sensor` does (counts measure either).
bool UnitFits(LogUnit unit, LogSensor sensor) {
  const UnitRow& r = Row(unit);
  return sensor == LogSensor::kAccelerometer ? r.accelerometer : r.gyroscope;
}

}  // namespace

std::string_view LogSensorName(LogSensor sensor) {
  return sensor == LogSensor::kAccelerometer ? "accelerometer" : "gyroscope";
}

std::string_view LogUnitName(LogUnit unit) { return Row(unit).name; }

std::string_view SiUnitName(LogSensor sensor) {
  return sensor == LogSensor::kAccelerometer ? "m/s^2" : "rad/s";
}

std::string_view BiasUnitName(LogSensor sensor) {
  return sensor == LogSensor::kAccelerometer ? "mg" : "dps";
}

double BiasUnitPerSi(LogSensor sensor) {
  return sensor == LogSensor::kAccelerometer ? MpsToMilliG(1.0) : kDegPerRad;
}

Eigen::Vector3d LogScale::ToSi(const Eigen::Vector3d& log_value) const {
  return gain.cwiseProduct(log_value);
}

Eigen::Vector3d LogScale::FromSi(const Eigen::Vector3d& si_reading) const {
  return si_reading.cwiseQuotient(gain);
}

void CheckLogScale(LogSensor sensor, LogUnit unit,
                   const std::optional<Eigen::Vector3d>& nominal_scale,
                   std::optional<LogUnit> nominal_unit, const ScaleFlags& flags) {
  const std::string sensor_name(LogSensorName(sensor));
  const auto refuse = [&](const std::string& what) {
    throw ConfigError(std::string(flags.units) + " " + std::string(LogUnitName(unit)) +
                      ": " + what);
  };
  const std::string scale_flag(flags.nominal_scale);
  if (!UnitFits(unit, sensor)) {
    refuse("is not a unit of the " + sensor_name +
           (sensor == LogSensor::kAccelerometer ? " (counts, mps2, g or mg)"
                                                : " (counts, dps or rps)"));
  }
  if (unit != LogUnit::kCounts) {
    if (nominal_scale) refuse(scale_flag + " is for a log in counts");
    return;
  }
  if (!nominal_scale) {
    refuse("give " + scale_flag + " S (counts per unit: the datasheet's sensitivity)");
  }
  for (int j = 0; j < 3; ++j) {
    const double s = (*nominal_scale)[j];
    if (!std::isfinite(s) || !(s > 0.0)) {
      refuse(scale_flag + " " + NumberText(s) + " must be finite and > 0");
    }
  }
  const LogUnit n = nominal_unit.value_or(DefaultNominalUnit(sensor));
  if (n == LogUnit::kCounts || !UnitFits(n, sensor)) {
    throw ConfigError(std::string(flags.nominal_unit) + " " +
                      std::string(LogUnitName(n)) + " is not a physical unit of the " +
                      sensor_name);
  }
}

LogScale MakeLogScale(LogSensor sensor, LogUnit unit,
                      const std::optional<Eigen::Vector3d>& nominal_scale,
                      std::optional<LogUnit> nominal_unit, const ScaleFlags& flags) {
  CheckLogScale(sensor, unit, nominal_scale, nominal_unit, flags);
  LogScale scale;
  scale.sensor = sensor;
  scale.unit = unit;
  if (unit != LogUnit::kCounts) {
    scale.gain.setConstant(SiPerUnit(unit));
    return scale;
  }
  scale.nominal_scale = *nominal_scale;
  scale.nominal_unit = nominal_unit.value_or(DefaultNominalUnit(sensor));
  scale.gain = nominal_scale->cwiseInverse() * SiPerUnit(scale.nominal_unit);
  return scale;
}

std::vector<Eigen::Vector3d> ReadingsToSi(std::span<const Eigen::Vector3d> readings,
                                          const LogScale& scale) {
  std::vector<Eigen::Vector3d> si;
  si.reserve(readings.size());
  for (const Eigen::Vector3d& l : readings) si.push_back(scale.ToSi(l));
  return si;
}

}  // namespace mpcal::experiments
