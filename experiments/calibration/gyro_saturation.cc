// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/gyro_saturation.h"

#include <algorithm>
#include <cmath>

#include "estimators/base/number_format.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

// The rails of the smallest k-bit range that holds [low, high].
struct Rails {
  double low = 0.0, high = 0.0;
};
Rails AdcRails(double low, double high) {
  for (int k = 8; k <= 32; ++k) {
    const double codes = std::ldexp(1.0, k);
    const Rails r =
        low >= 0.0 ? Rails{0.0, codes - 1.0} : Rails{-codes / 2.0, codes / 2.0 - 1.0};
    if (low >= r.low && high <= r.high) return r;
  }
  return {-INFINITY, INFINITY};
}

// Per axis, whether a reading is near a rail (counts) or the full scale.
class ClipTest {
 public:
  ClipTest(std::span<const Eigen::Vector3d> readings, const Eigen::Vector3d& zero_si,
           const SaturationOptions& options)
      : options_(options), zero_si_(zero_si) {
    if (options.units != LogUnit::kCounts) return;
    Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
    for (const Eigen::Vector3d& x : readings) {
      low = low.cwiseMin(x);
      high = high.cwiseMax(x);
    }
    for (int a = 0; a < 3; ++a) rails_[a] = AdcRails(low[a], high[a]);
  }
  bool Clipped(const Eigen::Vector3d& reading, const Eigen::Vector3d& si) const {
    for (int a = 0; a < 3; ++a) {
      if (options_.full_scale_radps &&
          std::abs(si[a] - zero_si_[a]) >=
              (1.0 - kRailMargin) * *options_.full_scale_radps) {
        return true;
      }
      if (options_.units != LogUnit::kCounts) continue;
      const double margin = kRailMargin * (rails_[a].high - rails_[a].low + 1.0);
      if (reading[a] <= rails_[a].low + margin || reading[a] >= rails_[a].high - margin) {
        return true;
      }
    }
    return false;
  }

 private:
  SaturationOptions options_;
  Eigen::Vector3d zero_si_;
  Rails rails_[3];
};

}  // namespace

std::vector<ClippedMotion> FindClippedMotions(
    std::span<const double> t, std::span<const Eigen::Vector3d> readings,
    std::span<const Eigen::Vector3d> si,
    const std::vector<estimators::SampleRange>& rests, const SaturationOptions& options) {
  Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  if (!rests.empty()) {
    for (std::size_t i = rests[0].begin; i < rests[0].end; ++i) zero += si[i];
    zero /= static_cast<double>(rests[0].end - rests[0].begin);
  }
  const ClipTest test(readings, zero, options);
  std::vector<ClippedMotion> clipped;
  for (std::size_t k = 0; k + 1 < rests.size(); ++k) {
    const std::size_t begin = rests[k].end - 1, end = rests[k + 1].begin;
    int n = 0;
    for (std::size_t i = begin; i <= end; ++i) n += test.Clipped(readings[i], si[i]);
    if (n > 0) {
      clipped.push_back({.motion = static_cast<int>(k),
                         .start_s = t[begin],
                         .end_s = t[end],
                         .clipped_samples = n});
    }
  }
  return clipped;
}

std::string ClippedMotionsNote(const std::vector<ClippedMotion>& clipped, int motions,
                               const SaturationOptions& options) {
  int samples = 0;
  std::string spans;
  for (const ClippedMotion& c : clipped) {
    samples += c.clipped_samples;
    spans += (spans.empty() ? "" : ", ") + FormatNumber(c.start_s) + " .. " +
             FormatNumber(c.end_s) + " s";
  }
  std::string where = options.units == LogUnit::kCounts
                          ? "within 2 % of the ADC's range from a rail"
                          : "";
  if (options.full_scale_radps) {
    where += std::string(where.empty() ? "" : " or ") +
             "at 98 % of --gyro-full-scale-dps " +
             FormatNumber(RadToDeg(*options.full_scale_radps));
  }
  return "the gyroscope may clip in " + std::to_string(clipped.size()) + " of " +
         std::to_string(motions) + " motions (" + std::to_string(samples) + " samples " +
         where + "; t = " + spans +
         "): they are left out of its fit, as a clipped rate loses rotation";
}

}  // namespace mpcal::experiments
