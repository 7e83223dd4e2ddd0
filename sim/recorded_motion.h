// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A recorded motion: the true specific force and angular rate of a sensor over time,
// which a study's gyroscope by integration simulates its readings on instead of the
// log generator's synthetic motion (a study's `log.motion`; SimulateMotionReadings in
// sim/log_generator.h).
//
// Frame and units: the body frame of sim/log_generator.h, the accelerometer's own
// (orthogonalised) axes, in which a calibration's corrected readings come out; f_b in
// m/s^2, w_b in rad/s (SI, as in every study).
//
// The CSV: '#' comment lines (CRLF or LF line ends), the header
//
//   t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps
//
// then one sample per line: seven decimal numbers (decimal_number.h), finite, the
// times strictly increasing. Rests: each run of consecutive rows whose rate is
// exactly 0 on all three axes is one static pose (its specific force is gravity in
// that pose); the rows between two rests are the motion from one to the next. A
// motion has at least 2 rests and at most kMaxMotionRows rows.

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/gyro/integration_data.h"

namespace mpcal::sim {

inline constexpr std::size_t kMaxMotionRows = std::size_t{1} << 24;

struct RecordedMotion {
  std::string name = {};       // the file it was read from (a study's `log.motion`)
  std::string sha256 = {};     // of that file's text, so that a run records what it used
  std::vector<double> t = {};  // [s], strictly increasing
  std::vector<Eigen::Vector3d> specific_force_mps2 = {};  // f_b, one per time
  std::vector<Eigen::Vector3d> rate_radps = {};           // w_b, one per time
  std::vector<estimators::SampleRange> rests = {};        // >= 2, in order
};

// The motion of a CSV's text; `source` names it in messages and in the motion.
// Throws std::invalid_argument "motion file '<source>' line <n>: ..." naming the
// column of a bad value: a missing or other header, a row of other than seven
// fields, a value that is not a finite decimal number, a time not after the one
// above, more than kMaxMotionRows rows, fewer than 2 rests.
RecordedMotion ParseRecordedMotionCsv(std::string_view text, const std::string& source);
// The same from a file (its sha256 recorded); also throws std::invalid_argument for
// a file that cannot be read, with the system's reason.
RecordedMotion ReadRecordedMotionCsv(const std::string& path);
// Makes the rests of `motion` exactly those its rates carry each other to: rate 0
// in every rest, and specific force gravity_mps2 u_k, u_0 the direction of the
// first rest's mean specific force and u_k+1 = R(Q_k)^T u_k, Q_k the rotation over
// the rows from rest k's last to rest k+1's first by the integration fit's own
// scheme (estimators::MotionRotation). The fit of noise-free readings on it then
// closes every motion and recovers the truth to rounding. The motions' rows are
// left as they are. Throws std::invalid_argument for gravity not finite and > 0
// or a motion without rests.
void CloseRests(RecordedMotion& motion, double gravity_mps2);

// The CSV of a motion (each line of `comment` as a '#' line first), every number
// as the shortest text that reads back as the same double. Throws
// std::invalid_argument for series of different lengths.
std::string RecordedMotionCsv(std::span<const double> t,
                              std::span<const Eigen::Vector3d> specific_force_mps2,
                              std::span<const Eigen::Vector3d> rate_radps,
                              const std::string& comment);

}  // namespace mpcal::sim
