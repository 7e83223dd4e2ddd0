// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Gyroscope samples that may be clipped: the ADC (or the sensor) at its full scale
// during a move. A clipped rate loses rotation, which the integration fit would
// otherwise take for a scale-factor or misalignment error (and its sigma0 for
// noise), so the motions that hold one are left out of the fit (GyroMotion::
// left_out) and named.
//
// A sample is clipped when an axis reads
//   counts       within kRailMargin of the k-bit ADC's range (2^k codes) from one of
//                its rails: 0 and 2^k - 1 when no reading is negative, -2^(k-1) and
//                2^(k-1) - 1 otherwise, k the smallest of 8 .. 32 whose range holds
//                every reading of the axis
//   full scale   (given, --gyro-full-scale-dps) |rate| >= (1 - kRailMargin) F, the
//                rate the reading less the first rest's mean, by the nominal scale
//                [rad/s] (a reading in counts carries its offset)
// The margin: a sensor's own full scale often ends before the ADC's codes do (a
// 16-bit gyro of a lab's log peaked at 856 and 65352 of 65535 in its moves), and 2 %
// of the range is far beyond any rest's reading.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "estimators/gyro/integration_data.h"
#include "experiments/calibration/log_units.h"

namespace mpcal::experiments {

inline constexpr double kRailMargin = 0.02;

struct ClippedMotion {
  int motion = 0;  // k: from rest k to rest k+1
  double start_s = 0.0, end_s = 0.0;
  int clipped_samples = 0;
};

struct SaturationOptions {
  LogUnit units = LogUnit::kCounts;        // of the readings as written
  std::optional<double> full_scale_radps;  // F
};

// The motions between consecutive rests (their samples [end_k - 1, begin_k+1]) that
// hold a clipped sample, in order. `readings` as written, `si` the same in rad/s.
std::vector<ClippedMotion> FindClippedMotions(
    std::span<const double> t, std::span<const Eigen::Vector3d> readings,
    std::span<const Eigen::Vector3d> si,
    const std::vector<estimators::SampleRange>& rests, const SaturationOptions& options);

// "the gyroscope reaches its full scale in 2 of 35 motions (t = 61.2 .. 63.2 s, ...)":
// the note of the left-out motions.
std::string ClippedMotionsNote(const std::vector<ClippedMotion>& clipped, int motions,
                               const SaturationOptions& options);

}  // namespace mpcal::experiments
