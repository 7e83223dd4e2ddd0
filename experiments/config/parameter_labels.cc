// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/parameter_labels.h"

#include <array>
#include <stdexcept>
#include <string>

#include "estimators/base/units.h"

namespace mpcal::experiments {

std::string_view SensorName(sim::SensorKind sensor) {
  return sensor == sim::SensorKind::kAccelerometer ? "accelerometer" : "gyroscope";
}

std::optional<sim::SensorKind> ParseSensorName(std::string_view name) {
  for (const auto kind : {sim::SensorKind::kAccelerometer, sim::SensorKind::kGyroscope}) {
    if (SensorName(kind) == name) return kind;
  }
  return std::nullopt;
}

estimators::Reference ReferenceOf(sim::SensorKind sensor) {
  return sensor == sim::SensorKind::kAccelerometer
             ? estimators::Reference::kGravity
             : estimators::Reference::kTurntableRate;
}

std::string_view MethodLabel(sim::SensorKind sensor, estimators::Method method) {
  return estimators::MethodName(method, ReferenceOf(sensor));
}

ParameterLabel LabelOf(sim::SensorKind sensor, int index) {
  using estimators::kBiasX;
  using estimators::kThetaYz;
  if (index < 0 || index >= estimators::kNumParams) {
    throw std::invalid_argument("LabelOf: parameter index " + std::to_string(index) +
                                " is outside [0, 9)");
  }
  static constexpr std::array<std::string_view, 3> kAxes = {"x", "y", "z"};
  static constexpr std::array<std::string_view, 3> kPlanes = {"yz", "zy", "zx"};
  const auto k = static_cast<std::size_t>(index % 3);
  if (index < kBiasX) return {"scale_factor", kAxes[k], "1", 1.0};
  if (index < kThetaYz) {
    if (sensor == sim::SensorKind::kAccelerometer) {
      return {"bias", kAxes[k], "mg", 1.0 / (1e-3 * kStandardGravityMps2)};
    }
    return {"bias", kAxes[k], "dps", kDegPerRad};
  }
  return {"nonorthogonality", kPlanes[k], "deg", kDegPerRad};
}

ParameterLabel FrameRotationLabel(int axis) {
  static constexpr std::array<std::string_view, 3> kAxes = {"x", "y", "z"};
  if (axis < 0 || axis >= 3) {
    throw std::invalid_argument("FrameRotationLabel: axis " + std::to_string(axis) +
                                " is outside [0, 3)");
  }
  return {"frame_rotation", kAxes[static_cast<std::size_t>(axis)], "deg", kDegPerRad};
}

}  // namespace mpcal::experiments
