// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/calibration_request.h"

#include <cmath>
#include <numbers>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

using estimators::Method;

constexpr ScaleFlags kGyroscopeFlags = {.units = "--gyro-units",
                                        .nominal_scale = "--gyro-nominal-scale",
                                        .nominal_unit = "--gyro-nominal-unit"};

[[noreturn]] void Refuse(const std::string& message) { throw ConfigError(message); }

void Positive(const std::string& flag, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    Refuse(flag + " " + NumberText(value) + " must be finite and > 0");
  }
}

void CheckValues(const CalibrationRequest& q) {
  if (q.gravity_mps2) Positive("--gravity-mps2", *q.gravity_mps2);
  if (q.turntable_rate_radps) {
    Positive("--turntable-rate-dps", RadToDeg(*q.turntable_rate_radps));
  }
  if (q.threshold) Positive("--threshold", *q.threshold);
  if (q.gyro_full_scale_radps) {
    Positive("--gyro-full-scale-dps", RadToDeg(*q.gyro_full_scale_radps));
  }
  Positive("--window-s", q.detection.window_s);
  Positive("--init-static-s", q.detection.init_static_s);
  const double min_s = q.detection.min_interval_s;
  if (!std::isfinite(min_s) || min_s < 0.0) {
    Refuse("--min-interval-s " + NumberText(min_s) + " must be finite and >= 0");
  }
  if (q.multipliers.empty()) Refuse("CalibrationRequest: no threshold multipliers");
  for (const double m : q.multipliers) Positive("a threshold multiplier", m);
  if (!(q.rate_tolerance > 0.0 && q.rate_tolerance < 0.5)) {
    Refuse("CalibrationRequest: rate_tolerance " + NumberText(q.rate_tolerance) +
           " must be in (0, 0.5)");
  }
  if (!(q.false_alarm_rate > 0.0 && q.false_alarm_rate < 1.0)) {
    Refuse("CalibrationRequest: false_alarm_rate " + NumberText(q.false_alarm_rate) +
           " must be in (0, 1)");
  }
}

// What `--sensor imu` leaves no choice in.
void CheckImuChoices(const CalibrationRequest& q) {
  const bool known_angle = GyroMethodOf(q) == GyroMethod::kKnownAngle;
  const bool mspm = q.method == CalibrationMethod::kMspm;
  if (q.method && *q.method != CalibrationMethod::kMpm && !mspm) {
    Refuse("--sensor imu calibrates the accelerometer by mpm or mspm: --method " +
           std::string(CalibrationMethodName(*q.method)) + " is not one");
  }
  if (mspm && !known_angle) {
    Refuse(
        "--sensor imu --method mspm needs --gyro-method known-angle: the integration "
        "method's weights take the accelerometer's mpm fit");
  }
  if (known_angle && q.gyro_bias) {
    Refuse(
        "--gyro-bias is the integration method's: by known angles the bias is the "
        "static intervals' (and the turns')");
  }
  if (q.latitude_rad) {
    if (known_angle) {
      Refuse("--latitude-deg is the integration method's (--gyro-method integration)");
    }
    if (q.gyro_bias && *q.gyro_bias != estimators::GyroBiasSource::kAllRests) {
      Refuse(
          "--latitude-deg needs --gyro-bias all-rests: north's heading is fitted from "
          "how the Earth's rate differs between the static intervals");
    }
    if (!(std::abs(*q.latitude_rad) <= std::numbers::pi / 2.0)) {
      Refuse("--latitude-deg " + NumberText(RadToDeg(*q.latitude_rad)) +
             " is not a latitude: it must be in [-90, 90]");
    }
  }
  if (!known_angle && (q.rotation_angle_rad || !q.rotation_intervals.empty())) {
    Refuse(
        "--rotation-angle-deg and rotation sections are for --gyro-method known-angle");
  }
  if (q.rotation_angle_rad &&
      !(std::isfinite(*q.rotation_angle_rad) && *q.rotation_angle_rad > 0.0)) {
    Refuse("--rotation-angle-deg " + NumberText(RadToDeg(*q.rotation_angle_rad)) +
           " must be finite and > 0 (each turn's sense is read from its integral)");
  }
  if (q.turntable_rate_radps) {
    Refuse(
        "--sensor imu needs no turntable: --turntable-rate-dps is for --sensor "
        "gyroscope (mmpm)");
  }
  if (q.weighting == FitWeighting::kFull) {
    Refuse(
        "--sensor imu with --weighting full: the gyroscope's weight takes the "
        "accelerometer's diagonal mpm fit; give --sensor accelerometer");
  }
}

void CheckReference(const CalibrationRequest& q) {
  if (FittedSensor(q) == LogSensor::kAccelerometer) {
    if (q.turntable_rate_radps) Refuse("--turntable-rate-dps is for a gyroscope");
    return;
  }
  if (q.gravity_mps2) Refuse("--gravity-mps2 is for an accelerometer");
  if (!q.turntable_rate_radps) {
    Refuse("--sensor gyroscope with " + std::string(MethodNameOf(q)) +
           " needs --turntable-rate-dps (the rate of a turntable log's segments); a "
           "log turned by hand, without a turntable, is calibrated by --sensor imu: "
           "the gyroscope from the rotations between the accelerometer's static "
           "poses, both sensors' columns of one log (t,ax,ay,az,gx,gy,gz)");
  }
}

void CheckScale(const CalibrationRequest& q) {
  if (NeedsNominalScaleEstimate(q)) {
    if (q.nominal_unit) Refuse("--nominal-unit needs --nominal-scale");
    return;
  }
  CheckLogScale(FittedSensor(q), q.units, q.nominal_scale, q.nominal_unit);
}

void CheckPositionsAndWeighting(const CalibrationRequest& q) {
  const bool known = KnownDirections(q);
  const std::string method =
      q.method ? std::string(CalibrationMethodName(*q.method)) : "";
  if (known && !q.positions) {
    Refuse("--method " + method +
           " needs --positions: the nominal direction of each interval");
  }
  if (q.positions && !known) {
    Refuse("--positions is for mspm and spm (the norm methods need none)");
  }
  if (q.weighting != FitWeighting::kFull) return;
  if (known) {
    Refuse("--weighting full is the Gauss-Helmert fit's (mpm, mmpm); --method " + method +
           " has no weight matrix to change");
  }
  if (q.reject_outliers) {
    Refuse(
        "--weighting full with --reject-outliers: the outlier test reads each "
        "interval's residual under the diagonal weight; give one of them");
  }
}

void CheckMounting(const CalibrationRequest& q) {
  if (q.mounting != estimators::MountingRotation::kEstimate) return;
  if (const auto refusal = estimators::MountingRotationRefusal(MethodOf(q))) {
    Refuse("--mounting-rotation estimate is for --method mspm: " + std::string(*refusal));
  }
}

// One sensor's fit: the rules of the method, mounting, reference, scale, positions,
// weighting.
void CheckOneSensor(const CalibrationRequest& q) {
  if (q.method == CalibrationMethod::kMmpm &&
      FittedSensor(q) == LogSensor::kAccelerometer) {
    Refuse("--method mmpm is the gyroscope's; use mpm for the accelerometer");
  }
  CheckMounting(q);
  CheckReference(q);
  CheckScale(q);
  CheckPositionsAndWeighting(q);
}

void CheckGyroscope(const CalibrationRequest& q) {
  if (!q.gyro_units && q.units != LogUnit::kCounts) {
    Refuse("--sensor imu with --units " + std::string(LogUnitName(q.units)) +
           " needs --gyro-units (dps or rps) for the gyroscope's columns");
  }
  const LogUnit units = GyroscopeUnits(q);
  if (units != LogUnit::kCounts && q.gyro_nominal_scale) {
    Refuse("--gyro-nominal-scale is for a gyroscope in counts");
  }
  if (units == LogUnit::kCounts && !q.gyro_nominal_scale) {
    Refuse(
        "a gyroscope in counts needs --gyro-nominal-scale (counts per "
        "--gyro-nominal-unit, default dps)");
  }
  CheckLogScale(LogSensor::kGyroscope, units, q.gyro_nominal_scale, q.gyro_nominal_unit,
                kGyroscopeFlags);
}

}  // namespace

std::string_view CalibrationSensorName(CalibrationSensor sensor) {
  switch (sensor) {
    case CalibrationSensor::kAccelerometer:
      return "accelerometer";
    case CalibrationSensor::kGyroscope:
      return "gyroscope";
    case CalibrationSensor::kImu:
      break;
  }
  return "imu";
}

std::string_view CalibrationMethodName(CalibrationMethod method) {
  switch (method) {
    case CalibrationMethod::kMpm:
      return "mpm";
    case CalibrationMethod::kMmpm:
      return "mmpm";
    case CalibrationMethod::kMspm:
      return "mspm";
    case CalibrationMethod::kSpm:
      break;
  }
  return "spm";
}

estimators::Method EstimatorOf(CalibrationMethod method) {
  switch (method) {
    case CalibrationMethod::kMpm:
    case CalibrationMethod::kMmpm:
      return Method::kNorm;
    case CalibrationMethod::kMspm:
      return Method::kKnownOrientationLsq;
    case CalibrationMethod::kSpm:
      break;
  }
  return Method::kSixPosition;
}

std::string_view FitWeightingName(FitWeighting weighting) {
  return weighting == FitWeighting::kFull ? "full" : "diagonal";
}

std::string_view GyroMethodName(GyroMethod method) {
  return method == GyroMethod::kKnownAngle ? "known-angle" : "integration";
}

void Validate(const CalibrationRequest& q) {
  CheckValues(q);
  if (q.sensor == CalibrationSensor::kImu) {
    CheckImuChoices(q);
    CheckOneSensor(AccelerometerRequest(q));
    CheckGyroscope(q);
    return;
  }
  if (q.gyro_units || q.gyro_nominal_scale || q.gyro_nominal_unit || q.gyro_bias ||
      q.gyro_full_scale_radps || q.gyro_time_offset || q.gyro_method ||
      q.rotation_angle_rad || q.latitude_rad) {
    Refuse(
        "--gyro-units, --gyro-nominal-scale, --gyro-nominal-unit, --gyro-bias, "
        "--gyro-full-scale-dps, --gyro-time-offset, --gyro-method, "
        "--rotation-angle-deg and --latitude-deg are for --sensor imu");
  }
  CheckOneSensor(q);
}

LogSensor FittedSensor(const CalibrationRequest& q) {
  return q.sensor == CalibrationSensor::kGyroscope ? LogSensor::kGyroscope
                                                   : LogSensor::kAccelerometer;
}

Method MethodOf(const CalibrationRequest& q) {
  return q.method ? EstimatorOf(*q.method) : Method::kNorm;
}

std::string_view MethodNameOf(const CalibrationRequest& q) {
  return estimators::MethodName(MethodOf(q), FittedSensor(q) == LogSensor::kAccelerometer
                                                 ? estimators::Reference::kGravity
                                                 : estimators::Reference::kTurntableRate);
}

bool KnownDirections(const CalibrationRequest& q) { return MethodOf(q) != Method::kNorm; }

CalibrationReference ResolveReference(const CalibrationRequest& q) {
  if (FittedSensor(q) == LogSensor::kAccelerometer) {
    return {.value = q.gravity_mps2.value_or(kStandardGravityMps2),
            .standard_gravity_default = !q.gravity_mps2};
  }
  return {.value = q.turntable_rate_radps.value_or(0.0),
          .standard_gravity_default = false};
}

bool NeedsNominalScaleEstimate(const CalibrationRequest& q) {
  return FittedSensor(q) == LogSensor::kAccelerometer && q.units == LogUnit::kCounts &&
         !q.nominal_scale;
}

LogScale GivenScale(const CalibrationRequest& q) {
  return MakeLogScale(FittedSensor(q), q.units, q.nominal_scale, q.nominal_unit);
}

std::vector<double> ThresholdMultipliers(const CalibrationRequest& q) {
  if (q.threshold) return {*q.threshold};
  return q.multipliers;
}

CalibrationRequest AccelerometerRequest(const CalibrationRequest& imu) {
  CalibrationRequest q = imu;
  q.sensor = CalibrationSensor::kAccelerometer;
  q.gyro_units.reset();
  q.gyro_nominal_scale.reset();
  q.gyro_nominal_unit.reset();
  q.gyro_bias.reset();
  q.gyro_full_scale_radps.reset();
  q.gyro_time_offset.reset();
  q.latitude_rad.reset();
  q.gyro_method.reset();
  q.rotation_angle_rad.reset();
  q.rotation_intervals.clear();
  return q;
}

GyroMethod GyroMethodOf(const CalibrationRequest& imu) {
  if (imu.gyro_method) return *imu.gyro_method;
  return imu.rotation_intervals.empty() ? GyroMethod::kIntegration
                                        : GyroMethod::kKnownAngle;
}

double RotationAngle(const CalibrationRequest& imu) {
  return imu.rotation_angle_rad.value_or(2.0 * std::numbers::pi);
}

estimators::GyroBiasSource GyroBias(const CalibrationRequest& imu) {
  return imu.gyro_bias.value_or(estimators::GyroBiasSource::kAllRests);
}

LogUnit GyroscopeUnits(const CalibrationRequest& imu) {
  return imu.gyro_units.value_or(LogUnit::kCounts);
}

LogScale GyroscopeScale(const CalibrationRequest& imu) {
  const LogUnit units = GyroscopeUnits(imu);
  std::optional<LogUnit> nominal_unit = imu.gyro_nominal_unit;
  if (units == LogUnit::kCounts && !nominal_unit) nominal_unit = LogUnit::kDps;
  return MakeLogScale(LogSensor::kGyroscope, units, imu.gyro_nominal_scale, nominal_unit,
                      kGyroscopeFlags);
}

}  // namespace mpcal::experiments
