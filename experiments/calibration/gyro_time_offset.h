// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The imu's gyroscope stream's offset against its accelerometer's, for the fit by
// integration: the offset estimated from the log's motions
// (estimators/gyro/stream_offset.h), given, or not looked at. An estimated offset is
// applied (the gyroscope's rate read d later, linearly interpolated) when its 95 %
// interval leaves out zero and it is more than a hundredth of the median period: a
// shorter one moves no rotation a log can see, and resampling by it would only
// smooth the noise. The gyroscope's white noise stays the one measured on the
// samples as recorded.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "estimators/gyro/stream_offset.h"
#include "estimators/model/calibration_model.h"

namespace mpcal::experiments {

// --gyro-time-offset: estimate (the default), none, or a known offset [s].
struct GyroTimeOffsetRequest {
  enum class Mode { kEstimate, kNone, kGiven } mode = Mode::kEstimate;
  double given_s = 0.0;  // kGiven: finite, |.| <= kMaxGyroTimeOffsetS
};

// The search's reach, and a given offset's limit [s].
inline constexpr double kMaxGyroTimeOffsetS = 0.25;

// "estimate", "none", or a decimal number of seconds within the limit; ConfigError
// naming --gyro-time-offset otherwise.
GyroTimeOffsetRequest ParseGyroTimeOffset(const std::string& text);

struct GyroTimeOffset {
  GyroTimeOffsetRequest request;
  std::optional<estimators::StreamOffset> estimate;  // kEstimate, when found
  double applied_s = 0.0;  // the offset the gyroscope's stream was read at
  std::string from;        // what was done, one sentence (calibration.json, report)
};

// The offset of `request` for the log (t, the accelerometer's readings corrected by
// accel_model from accel_si, the gyroscope's rate gyro_si in rad/s, between the
// rests), estimated over the motions with motion_used true; the caller reads the
// gyroscope at applied_s (estimators::ShiftedRate) when it is not 0.
GyroTimeOffset GyroStreamOffset(std::span<const double> t,
                                std::span<const Eigen::Vector3d> accel_si,
                                std::span<const Eigen::Vector3d> gyro_si,
                                const estimators::CalibrationModel& accel_model,
                                const std::vector<estimators::SampleRange>& rests,
                                const std::vector<bool>& motion_used,
                                const GyroTimeOffsetRequest& request);

}  // namespace mpcal::experiments
