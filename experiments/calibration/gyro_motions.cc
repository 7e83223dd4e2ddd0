// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/gyro_motions.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

constexpr std::size_t kNamedMotions = 3;

constexpr std::string_view kMotionColumns[] = {
    "motion",   "start_s",    "end_s",  "samples", "peak_rate_dps",
    "left_out", "misfit_deg", "sd_deg", "chi2",    "p_value"};

double PeakRate(const estimators::GyroMotion& motion,
                const estimators::GyroFrameModel& model) {
  double peak = 0.0;
  for (const Eigen::Vector3d& l : motion.readings) {
    peak = std::max(peak, model.Inverse(l).norm());
  }
  return peak;
}

}  // namespace

std::vector<GyroMotionCheck> CheckGyroMotions(
    const estimators::IntegrationData& data, const estimators::CalibrationModel& accel,
    double gravity, const estimators::GyroParamVector& xi,
    const estimators::IntegrationOptions& options,
    const std::vector<double>& headings_rad) {
  const estimators::GyroFrameModel model(xi);
  const std::vector<estimators::MotionResidual> residuals =
      estimators::IntegrationMotionResiduals(data, accel, gravity, model, options,
                                             headings_rad);
  std::vector<GyroMotionCheck> checks;
  for (std::size_t k = 0; k < data.motions.size(); ++k) {
    const estimators::GyroMotion& motion = data.motions[k];
    const estimators::MotionResidual& r = residuals[k];
    checks.push_back({.start_s = motion.t.front(),
                      .end_s = motion.t.back(),
                      .samples = static_cast<int>(motion.t.size()),
                      .peak_rate_radps = PeakRate(motion, model),
                      .left_out = r.left_out,
                      .misfit_rad = r.r.norm(),
                      .sd_rad = std::sqrt(r.covariance.trace() / 2.0),
                      .chi2 = r.chi2,
                      .p_value = std::exp(-r.chi2 / 2.0)});
  }
  return checks;
}

std::string MisfitMotionsNote(const std::vector<GyroMotionCheck>& motions) {
  std::vector<std::size_t> off;
  for (std::size_t k = 0; k < motions.size(); ++k) {
    if (!motions[k].left_out && motions[k].p_value < kMisfitP) off.push_back(k);
  }
  if (off.empty()) return "";
  std::sort(off.begin(), off.end(), [&](std::size_t a, std::size_t b) {
    return motions[a].chi2 > motions[b].chi2;
  });
  std::ostringstream s;
  s << off.size() << " of " << motions.size()
    << " motions miss the next rest's gravity direction by more than their noise "
       "gives (p < 0.001; motions.csv), the worst ";
  for (std::size_t i = 0; i < std::min(off.size(), kNamedMotions); ++i) {
    const GyroMotionCheck& m = motions[off[i]];
    s << (i ? ", " : "") << "motion " << off[i] << " (t = " << NumberText(m.start_s)
      << " .. " << NumberText(m.end_s) << " s, " << ReadableNumber(RadToDeg(m.misfit_rad))
      << " deg, chi2 " << ReadableNumber(m.chi2) << ")";
  }
  s << ": a bump, a pose that moved, a rate beyond the gyro's range or a stream "
       "offset the model does not explain";
  return s.str();
}

std::string GyroMotionsCsv(const std::vector<GyroMotionCheck>& motions) {
  std::ostringstream out;
  WriteCsvHeader(out, kMotionColumns);
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const GyroMotionCheck& m = motions[k];
    out << k << ',' << NumberText(m.start_s) << ',' << NumberText(m.end_s) << ','
        << m.samples << ',' << FormatNumber(RadToDeg(m.peak_rate_radps)) << ','
        << (m.left_out ? "true" : "false") << ',';
    if (m.left_out) {
      out << ",,,\n";  // no residual: not fitted
      continue;
    }
    out << FormatNumber(RadToDeg(m.misfit_rad)) << ',' << FormatNumber(RadToDeg(m.sd_rad))
        << ',' << FormatNumber(m.chi2) << ',' << FormatNumber(m.p_value) << '\n';
  }
  return out.str();
}

}  // namespace mpcal::experiments
