// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/internal/schema_access.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"

namespace mpcal::experiments::schema {

double Number(const SettingValue& value) {
  if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    return static_cast<double>(*integer);
  }
  return std::get<double>(value);
}

std::int64_t Integer(const SettingValue& value) { return std::get<std::int64_t>(value); }

bool Bool(const SettingValue& value) { return std::get<bool>(value); }

const std::string& Text(const SettingValue& value) {
  return std::get<std::string>(value);
}

const Eigen::Vector3d& Vector3(const SettingValue& value) {
  return std::get<Eigen::Vector3d>(value);
}

std::vector<double> Numbers(const SettingValue& value) {
  if (const auto* integers = std::get_if<std::vector<std::int64_t>>(&value)) {
    return std::vector<double>(integers->begin(), integers->end());
  }
  return std::get<std::vector<double>>(value);
}

std::vector<int> Sizes(const SettingValue& value) {
  const auto& integers = std::get<std::vector<std::int64_t>>(value);
  std::vector<int> sizes;
  for (const std::int64_t n : integers) sizes.push_back(static_cast<int>(n));
  return sizes;
}

const std::vector<std::string>& Texts(const SettingValue& value) {
  return std::get<std::vector<std::string>>(value);
}

Eigen::Vector3d ToSi3(const Unit& unit, const Eigen::Vector3d& value) {
  return {ToSi(unit, value.x()), ToSi(unit, value.y()), ToSi(unit, value.z())};
}

Eigen::Vector3d FromSi3(const Unit& unit, const Eigen::Vector3d& si) {
  return {FromSi(unit, si.x()), FromSi(unit, si.y()), FromSi(unit, si.z())};
}

std::string WithinReferenceMessage(const SensorStudyConfig& sensor, double min,
                                   double max) {
  const bool acc = sensor.kind == sim::SensorKind::kAccelerometer;
  const double k = std::abs(sensor.reference) * (acc ? MpsToMilliG(1.0) : RadToDeg(1.0));
  // The ends as a person reads them (3 digits: the limits are orders of magnitude).
  return "must be within [" + ThreeDigits(min * k) + ", " + ThreeDigits(max * k) + "] (" +
         NumberText(min) + " to " + NumberText(max) + " times " +
         (acc ? "gravity_mps2" : "turntable_rate_dps") +
         "): beyond, the bound and the fits are not computed in double precision";
}

SensorStudyConfig& SensorFor(StudyConfig& study, sim::SensorKind kind) {
  const auto at =
      std::find_if(study.sensors.begin(), study.sensors.end(),
                   [&](const SensorStudyConfig& s) { return s.kind >= kind; });
  if (at != study.sensors.end() && at->kind == kind) return *at;
  SensorStudyConfig sensor;
  sensor.kind = kind;
  // A sensor made in code without a reference key has the accelerometer's default.
  if (kind == sim::SensorKind::kAccelerometer) sensor.reference = kStandardGravityMps2;
  return *study.sensors.insert(at, sensor);
}

}  // namespace mpcal::experiments::schema
