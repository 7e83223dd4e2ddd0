// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What a calibration of a recorded log is asked to do, as a value: built from the
// flags of `mpcal calibrate` (commands/calibrate_command.cc maps each flag onto a
// field) or in code, checked by one Validate, and resolved by the decisions below,
// which CalibrateLog (log_calibration.h) and CalibrateImuLog (imu_calibration.h) take
// and nothing else repeats. The messages name the flags, since that is how a person
// asks; the same rules hold for a request made in code.
//
// The rules, in the order Validate checks them:
//   values       gravity, turntable rate, threshold, the multipliers finite and > 0;
//                window_s, init_static_s > 0, min_interval_s >= 0; the rate
//                tolerance in (0, 0.5), the false-alarm rate in (0, 1)
//   imu          the accelerometer by mpm, or by mspm on its faces' known directions,
//                and the gyroscope by integration (mpm only: its weights take the
//                accelerometer's mpm fit) or by known angles: no other --method, no
//                --turntable-rate-dps, the diagonal weight; --gyro-bias is the
//                integration's, --rotation-angle-deg (finite, > 0) and rotation
//                intervals the known angles'
//   one sensor   the --gyro-* settings are the imu's
//   method       mmpm is the gyroscope's (mpm names the same estimator with the
//                turntable's rate as K for a gyroscope: accepted)
//   mounting     the mounting rotation is estimated by mspm only
//                (estimators/model/mounting_rotation.h: spm cannot see it, the norm
//                methods by construction not)
//   reference    gravity is the accelerometer's, a turntable rate the gyroscope's,
//                and a gyroscope needs it (K of every method)
//   scale        the log's units fit the sensor; counts need a nominal scale,
//                except an accelerometer's, which is then estimated from the log
//                (NeedsNominalScaleEstimate), and --nominal-unit needs the scale
//   positions    mspm and spm need the nominal directions, the norm methods take none
//   weighting    the full weight is the Gauss-Helmert fit's (mpm, mmpm), and not
//                with reject_outliers (the outlier test reads each interval's
//                residual under the diagonal weight)
//   gyroscope    (imu) its units: given, or counts with the accelerometer's counts;
//                a nominal scale for counts only, and needed for counts

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/gyro/gyro_integration.h"
#include "estimators/solvers/method.h"
#include "experiments/calibration/gyro_time_offset.h"
#include "experiments/calibration/log_units.h"
#include "experiments/logs/imucal_sections.h"
#include "experiments/logs/static_intervals.h"
#include "experiments/logs/user_intervals.h"

namespace mpcal::experiments {

// The columns of the log: one sensor, or an IMU's both (the accelerometer by MPM,
// the gyroscope by the rotations between its static intervals).
enum class CalibrationSensor { kAccelerometer, kGyroscope, kImu };
// "accelerometer" | "gyroscope" | "imu".
std::string_view CalibrationSensorName(CalibrationSensor sensor);

// The paper's four methods by name. The norm method has two (estimators::Method
// kNorm): MPM with gravity as K, MMPM with a turntable's rate.
enum class CalibrationMethod { kMpm, kMmpm, kMspm, kSpm };
// "mpm" | "mmpm" | "mspm" | "spm".
std::string_view CalibrationMethodName(CalibrationMethod method);
estimators::Method EstimatorOf(CalibrationMethod method);

// The weight of the norm methods' fit: the paper's diagonal G (white noise), or the
// full covariance of the interval means under the random walk measured in the
// initial static stretch (drift_weight.h).
enum class FitWeighting { kDiagonal, kFull };
// "diagonal" | "full".
std::string_view FitWeightingName(FitWeighting weighting);

// The imu's gyroscope: by the rotations between the accelerometer's poses
// (estimators/gyro/gyro_integration.h), or by turns of known angle about the
// fixture's axes (estimators/gyro/known_angle.h).
enum class GyroMethod { kIntegration, kKnownAngle };
// "integration" | "known-angle".
std::string_view GyroMethodName(GyroMethod method);

struct CalibrationRequest {
  CalibrationSensor sensor = CalibrationSensor::kAccelerometer;
  // None: the norm method (mpm for an accelerometer, mmpm for a gyroscope).
  std::optional<CalibrationMethod> method;
  LogUnit units = LogUnit::kMps2;  // of the sensor's columns (imu: the accelerometer's)
  // Counts only: S [counts per nominal_unit], per axis; none for an accelerometer:
  // estimated from the log (calibration/nominal_scale.h).
  std::optional<Eigen::Vector3d> nominal_scale;
  std::optional<LogUnit> nominal_unit;  // default mps2 (accelerometer), dps (gyroscope)
  std::optional<double> gravity_mps2;   // K of an accelerometer; default 9.80665
  std::optional<double> turntable_rate_radps;  // K of a gyroscope
  IntervalOptions detection;
  // A fixed multiplier of the detector's threshold instead of the choice among
  // `multipliers` by the fit; ignored with user intervals.
  std::optional<double> threshold;
  std::vector<double> multipliers = {2, 2.5, 3, 4, 5, 6, 8, 10, 12, 15, 20, 30};
  double rate_tolerance = 0.2;  // MMPM: |omega - K| <= tolerance K is a rotation
  std::optional<UserIntervalFile> user_intervals;  // instead of detecting
  // SPM, MSPM: the nominal direction of the reference for each interval, in order.
  std::optional<std::vector<Eigen::Vector3d>> positions;
  // MSPM: the sensor's rotation in its fixture estimated with the nine, the
  // calibrated output then in the fixture's frame (mounting_rotation.h). Not by
  // default: it changes the frame of the output, a choice the user makes knowingly.
  estimators::MountingRotation mounting = estimators::MountingRotation::kNone;
  bool reject_outliers = false;
  double false_alarm_rate = 0.01;  // of the outlier test (fit_diagnostics.h)
  FitWeighting weighting = FitWeighting::kDiagonal;
  // The imu's gyroscope: its units (default: counts when `units` is counts), its
  // nominal scale and unit (default dps) for counts, and where its bias comes from
  // (default GyroBias's).
  std::optional<LogUnit> gyro_units;
  std::optional<Eigen::Vector3d> gyro_nominal_scale;
  std::optional<LogUnit> gyro_nominal_unit;
  std::optional<estimators::GyroBiasSource> gyro_bias;
  // The gyroscope's full scale [rad/s] (gyro_saturation.h), finite and > 0.
  std::optional<double> gyro_full_scale_radps;
  // Its stream's offset against the accelerometer's (gyro_time_offset.h).
  std::optional<GyroTimeOffsetRequest> gyro_time_offset;
  // The site's latitude [rad]: the Earth's rate modelled in the integration fit
  // (gyro_integration.h (EARTH)), which needs the bias from every rest.
  std::optional<double> latitude_rad;
  // The imu's gyroscope method (default GyroMethodOf's), the known angle of every
  // turn (default 2 pi; its magnitude: each turn's sense is its integral's) and the turns
  // as intervals (none: found between the rests, known_angle_segments.h).
  std::optional<GyroMethod> gyro_method;
  std::optional<double> rotation_angle_rad;
  std::vector<RotationInterval> rotation_intervals;
};

// Every rule of the header, once; throws ConfigError naming the flag (and value).
void Validate(const CalibrationRequest& request);

// ---- the decisions (for a validated request) ---------------------------------------

// The sensor whose columns one fit reads: the imu's is its accelerometer's.
LogSensor FittedSensor(const CalibrationRequest& request);
// The estimator: the method's, or the norm method.
estimators::Method MethodOf(const CalibrationRequest& request);
// The paper's name of that estimator for the fitted sensor ("mpm" with gravity,
// "mmpm" with a turntable's rate).
std::string_view MethodNameOf(const CalibrationRequest& request);
// Whether the estimator reads the intervals' nominal directions (SPM, MSPM).
bool KnownDirections(const CalibrationRequest& request);

// K [SI]: local gravity (given, or standard gravity by default) or the turntable's
// rate (given: Validate).
struct CalibrationReference {
  double value = 0.0;
  bool standard_gravity_default = false;  // gravity not given: 9.80665 used
};
CalibrationReference ResolveReference(const CalibrationRequest& request);

// An accelerometer in counts without a nominal scale: S is the radius of the sphere
// through its static interval means over K (nominal_scale.h).
bool NeedsNominalScaleEstimate(const CalibrationRequest& request);
// The log's scale when it is given (not estimated).
LogScale GivenScale(const CalibrationRequest& request);

// The detector's multipliers to try: the threshold alone, or the list.
std::vector<double> ThresholdMultipliers(const CalibrationRequest& request);

// The imu's accelerometer as a one-sensor request: the same log settings, the
// gyroscope's removed.
CalibrationRequest AccelerometerRequest(const CalibrationRequest& imu);
// Where the imu's gyroscope bias comes from: as given, or every rest (all rests).
// Measured on simulated handheld logs with each misfit the fit does not model
// (imu_bias_source_test.cc): the initial rest alone leaves the later rests' means
// off zero by the bias drift between them, which every rest averages out; the motions'
// pull on a joint bias is held by the rests' weight.
estimators::GyroBiasSource GyroBias(const CalibrationRequest& imu);
// The imu's gyroscope method: as given, or known angles when rotation intervals are
// given (a section list with turns asks for them), else integration.
GyroMethod GyroMethodOf(const CalibrationRequest& imu);
// The known angle of each turn [rad]: as given, or a full turn.
double RotationAngle(const CalibrationRequest& imu);
// The imu's gyroscope columns: their units and scale.
LogUnit GyroscopeUnits(const CalibrationRequest& imu);
LogScale GyroscopeScale(const CalibrationRequest& imu);

}  // namespace mpcal::experiments
