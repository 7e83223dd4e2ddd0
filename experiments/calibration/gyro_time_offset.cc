// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/gyro_time_offset.h"

#include <algorithm>
#include <cmath>

#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"

namespace mpcal::experiments {
namespace {

constexpr double kMsPerS = 1000.0;

std::string Ms(double s) { return ReadableNumber(s * kMsPerS) + " ms"; }

// The gyroscope's mean over the rests, its bias to a good first order: the offset's
// residual (O) is then the motion's rate alone.
std::vector<Eigen::Vector3d> RateLessRestMean(
    std::span<const Eigen::Vector3d> gyro_si,
    const std::vector<estimators::SampleRange>& rests) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double samples = 0.0;
  for (const estimators::SampleRange& r : rests) {
    for (std::size_t k = r.begin; k < r.end; ++k) sum += gyro_si[k];
    samples += static_cast<double>(r.end - r.begin);
  }
  const Eigen::Vector3d mean = sum / samples;
  std::vector<Eigen::Vector3d> rate(gyro_si.begin(), gyro_si.end());
  for (Eigen::Vector3d& w : rate) w -= mean;
  return rate;
}

// The estimate's words, and whether it is applied (the header's rule).
std::string Estimated(const estimators::StreamOffset& e, double period, bool& apply) {
  const double d = e.offset_s, half = e.half_interval_s;
  std::string text = "estimated from " + std::to_string(e.motions) +
                     " motions: the gyroscope's stream late by " +
                     ReadableNumber(d * kMsPerS, e.sd_s * kMsPerS) + " +- " +
                     ReadableNumber(e.sd_s * kMsPerS, e.sd_s * kMsPerS) + " ms (95 %: " +
                     ReadableNumber((d - half) * kMsPerS, e.sd_s * kMsPerS) + " to " +
                     ReadableNumber((d + half) * kMsPerS, e.sd_s * kMsPerS) + " ms)";
  const bool at_edge = std::abs(d) > kMaxGyroTimeOffsetS - period;
  apply = !at_edge && std::abs(d) > half && std::abs(d) > 0.01 * period;
  if (at_edge) {
    return text + ", at the edge of the +-" + Ms(kMaxGyroTimeOffsetS) +
           " search and not applied: give the offset with --gyro-time-offset SECONDS";
  }
  if (!apply) {
    return text +
           ", not told from zero (within its interval or a hundredth of a "
           "period) and not applied";
  }
  return text + ", applied before the fit";
}

}  // namespace

GyroTimeOffsetRequest ParseGyroTimeOffset(const std::string& text) {
  if (text == "estimate") return {};
  if (text == "none") return {.mode = GyroTimeOffsetRequest::Mode::kNone, .given_s = 0.0};
  const DecimalNumber n = ParseDecimal(text);
  if (!n.value || std::abs(*n.value) > kMaxGyroTimeOffsetS) {
    throw ConfigError("--gyro-time-offset '" + text +
                      "': give estimate, none, or the gyroscope stream's delay in "
                      "seconds within +-" +
                      ReadableNumber(kMaxGyroTimeOffsetS) + " (0.05: 50 ms late)");
  }
  return {.mode = GyroTimeOffsetRequest::Mode::kGiven, .given_s = *n.value};
}

GyroTimeOffset GyroStreamOffset(std::span<const double> t,
                                std::span<const Eigen::Vector3d> accel_si,
                                std::span<const Eigen::Vector3d> gyro_si,
                                const estimators::CalibrationModel& accel_model,
                                const std::vector<estimators::SampleRange>& rests,
                                const std::vector<bool>& motion_used,
                                const GyroTimeOffsetRequest& request) {
  using Mode = GyroTimeOffsetRequest::Mode;
  GyroTimeOffset out{
      .request = request, .estimate = std::nullopt, .applied_s = 0.0, .from = ""};
  const std::string flag =
      " (--gyro-time-offset " +
      std::string(request.mode == Mode::kNone    ? "none"
                  : request.mode == Mode::kGiven ? NumberText(request.given_s)
                                                 : "estimate") +
      ")";
  if (request.mode == Mode::kNone) {
    out.from = "not estimated: the streams taken as aligned" + flag;
    return out;
  }
  if (request.mode == Mode::kGiven) {
    out.applied_s = request.given_s;
    out.from = "given, the gyroscope's stream late by " + Ms(request.given_s) +
               ", applied before the fit" + flag;
  } else {
    std::vector<Eigen::Vector3d> force;
    force.reserve(accel_si.size());
    for (const Eigen::Vector3d& l : accel_si) force.push_back(accel_model.Inverse(l));
    out.estimate =
        estimators::EstimateStreamOffset(t, force, RateLessRestMean(gyro_si, rests),
                                         rests, motion_used, kMaxGyroTimeOffsetS);
    if (!out.estimate) {
      out.from =
          "not estimated: fewer than two motions tilt the sensor; the streams "
          "taken as aligned" +
          flag;
      return out;
    }
    bool apply = false;
    out.from = Estimated(*out.estimate, estimators::MedianPeriod(t), apply) + flag;
    if (apply) out.applied_s = out.estimate->offset_s;
  }
  return out;
}

}  // namespace mpcal::experiments
