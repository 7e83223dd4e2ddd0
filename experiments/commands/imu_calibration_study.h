// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The study of an IMU's calibration (calibrate --sensor imu): the accelerometer's
// (calibration_study.h) with the gyroscope by integration on the log's own motion
// (motion.csv), its fitted twelve as the truth and its measured white noise.
//
// The motion's truth. A trial adds the study's noise to the truth, so noise in the
// truth would be counted twice where the fit averages it: at the rests. There the
// truth is exact: zero rate, and gravity along the direction the rest's calibrated
// accelerometer mean gives for the first rest, then along the direction the
// calibrated rates carry it to over each motion (estimators::MotionRotation, the
// fit's own scheme), so that the fit of a noise-free trial closes every motion and
// recovers the truth. In the motions the truth is the calibrated readings as they
// are: their noise is a fixed part of a signal hundreds of times larger, which adds
// nothing the fit averages; a smoothing would take the handheld moves' fast peaks
// with it (what sets the scale factors' information) and buy nothing, since the
// rests are closed by construction. The accelerometer in the motions (calibrated,
// as recorded) is read by no fit.

#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>

#include "experiments/calibration/imu_calibration.h"
#include "experiments/config/study_config.h"
#include "sim/recorded_motion.h"

namespace mpcal::experiments {

// motion.csv's motion, named `name`: the rows from the first used rest's first
// sample to the last's last, the readings in SI (the gyroscope's aligned by its
// applied time offset) calibrated by `result`.
sim::RecordedMotion CalibrationMotion(std::span<const double> t,
                                      std::span<const Eigen::Vector3d> accelerometer_si,
                                      std::span<const Eigen::Vector3d> gyroscope_si,
                                      const ImuCalibrationResult& result,
                                      const std::string& name);

// The IMU's study: CalibrationStudy's (its arguments) with noise_generation raw and
// the gyroscope by integration on `motion` (whose sha256 the caller sets, of the
// text it writes), its turntable_rate_dps (the scale of its design scores only) the
// RMS rate of the motion's moving rows. Validated.
StudyConfig CalibrationImuStudy(const ImuCalibrationResult& result, double sample_rate_hz,
                                const std::string& positions_csv,
                                std::shared_ptr<const sim::RecordedMotion> motion,
                                int trials, const std::string& made_by);

}  // namespace mpcal::experiments
