// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/plan_target.h"

#include <array>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <set>
#include <span>

#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/model/calibration_model.h"
#include "experiments/config/config_yaml.h"
#include "experiments/config/parameter_labels.h"

namespace mpcal::experiments {
namespace {

struct UnitFactor {
  std::string_view name;
  double si_per_unit;
};

constexpr double kDegPerSecond = kRadPerDeg;
constexpr std::array kScaleUnits = {UnitFactor{"ppm", kPpm}, UnitFactor{"%", 1e-2}};
constexpr std::array kAccelerationUnits = {
    UnitFactor{"mg", 1e-3 * kStandardGravityMps2},
    UnitFactor{"ug", 1e-6 * kStandardGravityMps2}, UnitFactor{"g", kStandardGravityMps2},
    UnitFactor{"mps2", 1.0}, UnitFactor{"m/s^2", 1.0}};
constexpr std::array kRateUnits = {UnitFactor{"dps", kDegPerSecond},
                                   UnitFactor{"deg/s", kDegPerSecond},
                                   UnitFactor{"dph", kDegPerSecond / 3600.0},
                                   UnitFactor{"deg/h", kDegPerSecond / 3600.0},
                                   UnitFactor{"rps", 1.0},
                                   UnitFactor{"rad/s", 1.0}};
constexpr std::array kAngleUnits = {UnitFactor{"deg", kRadPerDeg},
                                    UnitFactor{"arcsec", kRadPerDeg / 3600.0},
                                    UnitFactor{"mrad", 1e-3}, UnitFactor{"rad", 1.0}};

constexpr std::array kParameters = {std::string_view{"scale_factor"},
                                    std::string_view{"bias"},
                                    std::string_view{"nonorthogonality"}};

std::span<const UnitFactor> UnitsOf(sim::SensorKind sensor, int parameter) {
  if (parameter == 0) return kScaleUnits;
  if (parameter == 2) return kAngleUnits;
  return sensor == sim::SensorKind::kAccelerometer
             ? std::span<const UnitFactor>(kAccelerationUnits)
             : std::span<const UnitFactor>(kRateUnits);
}

// Every key a target takes: SENSOR.PARAMETER and SENSOR.PARAMETER.AXIS.
std::vector<std::string> TargetKeys() {
  std::vector<std::string> keys;
  for (const auto sensor :
       {sim::SensorKind::kAccelerometer, sim::SensorKind::kGyroscope}) {
    for (int p = 0; p < 3; ++p) {
      const std::string key =
          std::string(SensorName(sensor)) + "." + std::string(kParameters[p]);
      keys.push_back(key);
      for (int axis = 0; axis < 3; ++axis) {
        keys.push_back(key + "." + std::string(LabelOf(sensor, 3 * p + axis).axis));
      }
    }
  }
  return keys;
}

[[noreturn]] void Fail(std::string_view text, const std::string& why) {
  throw ConfigError("--target '" + std::string(text) + "': " + why +
                    " (a target is KEY<=VALUE with a unit, e.g. "
                    "accelerometer.bias<=0.5mg)");
}

// The key's sensor and parameter indices; Fail with the nearest key when unknown.
void ReadKey(std::string_view text, const std::string& key, PlanTarget& target) {
  for (const auto sensor :
       {sim::SensorKind::kAccelerometer, sim::SensorKind::kGyroscope}) {
    for (int p = 0; p < 3; ++p) {
      const std::string base =
          std::string(SensorName(sensor)) + "." + std::string(kParameters[p]);
      if (key == base) {
        target.sensor = sensor;
        target.indices = {3 * p, 3 * p + 1, 3 * p + 2};
        return;
      }
      for (int axis = 0; axis < 3; ++axis) {
        if (key == base + "." + std::string(LabelOf(sensor, 3 * p + axis).axis)) {
          target.sensor = sensor;
          target.indices = {3 * p + axis};
          return;
        }
      }
    }
  }
  const std::vector<std::string> keys = TargetKeys();
  const std::vector<std::string_view> names(keys.begin(), keys.end());
  Fail(text, "unknown key '" + key + "'" + config_yaml::SuggestName(key, names));
}

std::string UnitList(std::span<const UnitFactor> units, bool plain_allowed) {
  std::string list;
  for (const UnitFactor& u : units)
    list += (list.empty() ? "" : ", ") + std::string(u.name);
  return plain_allowed ? list + " or none" : list;
}

}  // namespace

PlanTarget ParsePlanTarget(std::string_view text) {
  const std::size_t op = text.find("<=");
  if (op == std::string_view::npos) Fail(text, "no '<='");
  PlanTarget target;
  target.text = std::string(text);
  target.key = std::string(text.substr(0, op));
  ReadKey(text, target.key, target);
  const int parameter = target.indices.front() / 3;
  const std::span<const UnitFactor> units = UnitsOf(target.sensor, parameter);
  std::string_view value_text = text.substr(op + 2);
  // The longest unit the value ends with ("m/s^2" before "g", "mrad" before "rad").
  const UnitFactor* unit = nullptr;
  for (const UnitFactor& u : units) {
    if (value_text.ends_with(u.name) &&
        (unit == nullptr || u.name.size() > unit->name.size())) {
      unit = &u;
    }
  }
  if (unit != nullptr) value_text.remove_suffix(unit->name.size());
  while (value_text.ends_with(' ')) value_text.remove_suffix(1);
  const DecimalNumber number = ParseDecimal(value_text);
  const bool plain_allowed = parameter == 0;
  if (!number.value) {
    Fail(text, "the value '" + std::string(value_text) + "' " +
                   (unit == nullptr ? "is not a number with a unit of " + target.key +
                                          " (" + UnitList(units, plain_allowed) + ")"
                                    : number.problem));
  }
  if (unit == nullptr && !plain_allowed) {
    Fail(text, "no unit: " + target.key + " takes " + UnitList(units, false));
  }
  if (!(*number.value > 0.0)) Fail(text, "the limit must be > 0");
  target.value = *number.value;
  target.unit = unit == nullptr ? "" : std::string(unit->name);
  target.si_per_unit = unit == nullptr ? 1.0 : unit->si_per_unit;
  target.limit_si = target.value * target.si_per_unit;
  if (!std::isfinite(target.limit_si)) Fail(text, "the limit must be finite");
  return target;
}

PlanTarget ScaledTarget(const PlanTarget& target, double factor) {
  PlanTarget scaled = target;
  scaled.value *= factor;
  scaled.limit_si *= factor;
  scaled.text = target.key + "<=" + NumberText(scaled.value) + scaled.unit;
  return scaled;
}

std::vector<PlanTarget> SigmaTargets(std::span<const PlanTarget> targets,
                                     std::optional<double> yield_pct) {
  std::vector<PlanTarget> sigma(targets.begin(), targets.end());
  if (!yield_pct) return sigma;
  for (PlanTarget& target : sigma) {
    std::set<int> limited;  // m_s: the parameters of its sensor the targets limit
    for (const PlanTarget& t : targets) {
      if (t.sensor == target.sensor) limited.insert(t.indices.begin(), t.indices.end());
    }
    const double each =
        std::pow(0.01 * *yield_pct, 1.0 / static_cast<double>(limited.size()));
    const double z = boost::math::quantile(boost::math::normal(), 0.5 * (1.0 + each));
    target = ScaledTarget(target, 1.0 / z);
  }
  return sigma;
}

}  // namespace mpcal::experiments
