// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The `log` section of a study file: how `mpcal simulate-log` writes one trial of the
// study as the text a logger records (sim/log_generator.h has the physics). In SI,
// but for the counts per unit of a log in counts, which are the logger's own.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/recorded_motion.h"

namespace mpcal::experiments {

// A recorded motion as a study holds it (`log.motion`): two studies with the same
// file (its path as the study names it, and its digest) are the same study.
struct MotionFile {
  std::shared_ptr<const sim::RecordedMotion> motion;  // never null

  bool operator==(const MotionFile& other) const {
    return motion->name == other.motion->name && motion->sha256 == other.motion->sha256;
  }
};

struct LogSettings {
  double initial_static_s = 40.0;  // static at the first position, >= 0 [s]
  double motion_s = 2.0;           // each reorientation, > 0 [s]
  double handheld_rad = 0.0;       // wobble of each reorientation, >= 0
  double twist_rad = 0.0;          // random twist about the new up, >= 0
  double timestamp_jitter = 0.0;   // of the sample period, in [0, 0.45]
  // What a real IMU's log has and a calibration may not model (sim/log_generator.h):
  // the gyroscope's stream late against the accelerometer's, |.| <= 1 [s]; the
  // Earth's rate at a latitude, |.| <= pi/2; the gyroscope clipped at a full scale,
  // > 0 [rad/s].
  double gyroscope_late_s = 0.0;
  std::optional<double> latitude_rad;
  std::optional<double> gyroscope_full_scale_radps;
  // A six-face session's turns of known angle about the fixture's axes
  // (sim/log_generator.h: turns): the angle (absent: no turns), each turn's
  // duration, and whether each is followed by one back.
  std::optional<double> known_angle_turn_rad;
  double known_angle_turn_s = 4.0;
  bool known_angle_both_senses = false;
  // Raw ADC counts: reading = round(offset + S l), with S the counts per unit of
  // each sensor (m/s^2, deg/s); absent: the log in units (m/s^2 and deg/s).
  std::optional<double> adc_offset_counts;
  double accelerometer_counts_per_mps2 = 0.0;  // > 0 with an offset
  double gyroscope_counts_per_dps = 0.0;       // > 0 with an offset
  // The gyroscope by integration on this motion instead of the generated one
  // (sim/recorded_motion.h; IntegrationDesign::motion): the motion keys above are
  // then simulate-log's only.
  std::optional<MotionFile> motion;
  // The motions the gyroscope's integration leaves out of its fit (0-based: motion
  // k from pose k to pose k + 1, as motions.csv numbers them), ascending: those a
  // calibration left out for clipping (estimators::GyroMotion::left_out).
  std::vector<int> motions_left_out;

  bool operator==(const LogSettings&) const = default;
};

}  // namespace mpcal::experiments
