// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How the nine parameters are named and shown in tables: parameter, axis, unit, and
// the factor from SI (the code's unit) to the display unit.
//
//   parameter         axes          unit (accelerometer / gyroscope)
//   scale_factor      x y z         1
//   bias              x y z         mg / dps
//   nonorthogonality  yz zy zx      deg

#include <optional>
#include <string_view>

#include "estimators/model/calibration_model.h"
#include "estimators/solvers/method.h"
#include "sim/sensor_truth.h"

namespace mpcal::experiments {

struct ParameterLabel {
  std::string_view parameter;  // scale_factor | bias | nonorthogonality
  std::string_view axis;       // x y z | yz zy zx
  std::string_view unit;       // 1 | mg | dps | deg
  double si_to_display = 1.0;  // display value = SI value * si_to_display
};

// The label of parameter `index` (0..8, the order of xi) of `sensor`.
ParameterLabel LabelOf(sim::SensorKind sensor, int index);
// The gyroscope's frame rotation rho (estimators/gyro/gyro_frame_model.h), axis 0..2:
// frame_rotation, x y z, deg.
ParameterLabel FrameRotationLabel(int axis);

// "accelerometer" | "gyroscope", and back (empty for any other text).
std::string_view SensorName(sim::SensorKind sensor);
std::optional<sim::SensorKind> ParseSensorName(std::string_view name);

// The reference of a sensor's norm method: gravity (accelerometer, MPM) or the
// turntable rate (gyroscope, MMPM).
estimators::Reference ReferenceOf(sim::SensorKind sensor);

// The method as the study file names it: spm | mspm | mpm (accelerometer) | mmpm
// (gyroscope: the norm method on a turntable); estimators::MethodName of the
// sensor's reference.
std::string_view MethodLabel(sim::SensorKind sensor, estimators::Method method);

}  // namespace mpcal::experiments
