// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// calibration.json: a calibration from a recorded log, in the units of the log, for
// people and for other tools.
//
//   parameters        scale_factor [3] (relative to the nominal scale for a count
//                     log), bias [3] (log units), nonorthogonality_deg [3]: the
//                     paper's Eq. (4) convention
//   standard_deviation            the same keys: max(1, sigma0) times the bound
//                                 (log_calibration.h: CalibrationResult::covariance)
//   standard_deviation_a_priori   the bound of the calibration's own design (the
//                                 measured white noise): `mpcal crlb design.yaml`
//   covariance        9 x 9, max(1, sigma0^2) times the bound's, in the order and
//                     units of the parameters
//   frame             "sensor", or "fixture" with the mounting rotation estimated
//                     (mspm --mounting-rotation estimate): the frame of the
//                     calibrated output (estimators/model/mounting_rotation.h)
//   mounting_rotation with it only: rotation_vector_deg [3] phi, its
//                     standard_deviation_deg (max(1, sigma0) times the bound) and
//                     standard_deviation_a_priori_deg; the bound of the nine above
//                     is then that of the twelve
//   correction        offset o [3] (log units), matrix M [3 x 3] (SI per log unit):
//                     the calibrated reading x = M (l - o) [m/s^2 | rad/s] in that
//                     frame (M = R T^-1 G with the rotation, (M2)), the
//                     convention-free form any tool can apply
//   conventions       the same correction as the upper-triangular misalignment x
//                     scale x bias of [Tedaldi2014] and the lower-triangular
//                     intrinsics of [Rehder2016]
//                     (estimators/model/calibration_conventions.h), in log units, with
//                     the rotation between their frames and ours
//
// Beside it, calibrate writes the same correction in imucal's form,
// calibration.imucal.json (imucal_file.h).
//
// With the log's path, size and SHA-256, its column spec and units, the command,
// version and revision. ParseCalibrationFile reads back what `mpcal apply` needs.
//
// An IMU's file (`calibrate --sensor imu`): "sensor": "imu", and an
// "accelerometer" and a "gyroscope" object, each with the keys of a single
// sensor's file (and its format keys, so that either can be cut out and used
// alone). The gyroscope's (method "integration", imu_calibration.h) has the
// paper's nine parameters and frame_rotation_deg, 12 x 12 covariance, and its
// correction maps the log's gyro reading into the accelerometer's frame, in rad/s
// ("frame": "accelerometer"); it has no "conventions" (those forms have no rotation
// to the other sensor). By turns of known angle (method "known_angle",
// known_angle_calibration.h) the same twelve, frame_rotation_deg the gyroscope's
// rotation in the fixture, "frame": "fixture", and the turns used ("segments": name,
// start_s, end_s, axis, angle_deg, chi2) instead of the rests and clipped motions.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/calibration/imu_calibration.h"
#include "experiments/calibration/log_calibration.h"
#include "experiments/calibration/log_units.h"

namespace mpcal::experiments {

// Where the calibrated log came from and how the calibration was asked for.
struct CalibrationProvenance {
  std::string log_path;
  std::uintmax_t log_bytes = 0;
  std::string log_sha256;
  std::string columns;  // the column spec of the sensor's readings
  std::string command;
  std::string version;
  std::string revision;
};

// The file of one sensor's calibration, in the units of its setup.
std::string CalibrationJson(const CalibrationResult& result,
                            const CalibrationProvenance& provenance);

// A log file as calibration.json names it.
struct CalibrationLogFile {
  std::string path;
  std::uintmax_t bytes = 0;
  std::string sha256;
};

// The IMU's file; `gyroscope_columns` is the gyroscope's column spec (provenance
// has the accelerometer's), of `gyroscope_file` when it has its own (--gyro-log),
// else of the accelerometer's log. The gyroscope's "log" names its file either way.
std::string ImuCalibrationJson(
    const ImuCalibrationResult& result, const CalibrationProvenance& provenance,
    const std::string& gyroscope_columns,
    const std::optional<CalibrationLogFile>& gyroscope_file = std::nullopt);

// What applying a calibration needs: which columns, in what units, and the
// correction x = matrix (l - offset).
struct AppliedCalibration {
  LogSensor sensor = LogSensor::kAccelerometer;
  std::string columns;
  std::string log_unit;  // as recorded (for messages)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  // An accelerometer's K ("reference" of kind gravity), when the file has it.
  std::optional<double> gravity_mps2;
};

// Reads calibration.json (any file with those fields: the other keys are not
// needed): one sensor's correction, or an IMU file's two (accelerometer first); or
// imucal's calibration file (a "cal_type" key: imucal_file.h, AppliedFromImucal).
// Throws ConfigError naming `source` and the field: not JSON, not a calibration of
// format 1, a missing or mistyped field, a non-finite number, a singular matrix.
std::vector<AppliedCalibration> ParseCalibrationFile(const std::string& text,
                                                     const std::string& source);

// The same from a file, read under limits (estimators/base/text_file.h: 16 MiB, no
// NUL byte; mpcal's own are a few KB). ConfigError also when it cannot be read.
std::vector<AppliedCalibration> ReadCalibrationFile(const std::filesystem::path& path);

}  // namespace mpcal::experiments
