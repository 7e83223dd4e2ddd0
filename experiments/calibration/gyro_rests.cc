// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/gyro_rests.h"

#include <sstream>
#include <stdexcept>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"

namespace mpcal::experiments {
namespace {

constexpr std::string_view kRestColumns[] = {
    "interval",   "start_s",    "end_s",    "samples",     "mean_x_dps",
    "mean_y_dps", "mean_z_dps", "sd_x_dps", "sd_y_dps",    "sd_z_dps",
    "z_x",        "z_y",        "z_z",      "bias_source", "reads_zero"};

bool ReadsZero(const Eigen::Vector3d& mean, const Eigen::Vector3d& sd,
               bool earth_modelled) {
  const double earth = earth_modelled ? 0.0 : kEarthRateRadPerS;
  return (mean.cwiseAbs().array() <= kRestSigmas * sd.array() + earth).all();  // (REST)
}

}  // namespace

std::vector<GyroRest> CheckGyroRests(const estimators::IntegrationData& data,
                                     const std::vector<GyroRestTimes>& times,
                                     const estimators::GyroParamVector& xi,
                                     const estimators::GyroParamMatrix& covariance,
                                     estimators::GyroBiasSource bias,
                                     const std::vector<Eigen::Vector3d>& earth_rate) {
  if (times.size() != data.poses.size() ||
      (!earth_rate.empty() && earth_rate.size() != data.poses.size())) {
    throw std::invalid_argument("CheckGyroRests: " + std::to_string(times.size()) +
                                " times and " + std::to_string(earth_rate.size()) +
                                " Earth rates for " + std::to_string(data.poses.size()) +
                                " poses");
  }
  const estimators::GyroFrameModel model(xi);
  const Eigen::Matrix3d s = model.InverseJacobianObservation();  // S
  const Eigen::Matrix3d bias_cov =
      covariance.block<3, 3>(estimators::kBiasX, estimators::kBiasX);
  const double variance = data.gyroscope_sigma * data.gyroscope_sigma;
  std::vector<GyroRest> rests;
  for (std::size_t k = 0; k < data.poses.size(); ++k) {
    const estimators::StaticPose& pose = data.poses[k];
    const Eigen::Matrix3d own = variance / pose.samples * Eigen::Matrix3d::Identity();
    GyroRest rest{
        .start_s = times[k].start_s,
        .end_s = times[k].end_s,
        .samples = pose.samples,
        .mean_radps =
            earth_rate.empty()
                ? model.Inverse(pose.gyroscope_mean)
                : Eigen::Vector3d(model.Inverse(pose.gyroscope_mean) - earth_rate[k]),
        .sd_radps = (s * (own + bias_cov) * s.transpose()).diagonal().cwiseSqrt(),
        .bias_source = bias == estimators::GyroBiasSource::kAllRests || k == 0};
    rest.reads_zero = ReadsZero(rest.mean_radps, rest.sd_radps, !earth_rate.empty());
    rests.push_back(rest);
  }
  return rests;
}

std::string GyroRestsCsv(const std::vector<GyroRest>& rests) {
  std::ostringstream out;
  WriteCsvHeader(out, kRestColumns);
  for (std::size_t k = 0; k < rests.size(); ++k) {
    const GyroRest& r = rests[k];
    out << k << ',' << NumberText(r.start_s) << ',' << NumberText(r.end_s) << ','
        << r.samples;
    for (int a = 0; a < 3; ++a) out << ',' << FormatNumber(RadToDeg(r.mean_radps[a]));
    for (int a = 0; a < 3; ++a) out << ',' << FormatNumber(RadToDeg(r.sd_radps[a]));
    for (int a = 0; a < 3; ++a) {
      out << ','
          << FormatNumber(r.sd_radps[a] > 0.0 ? r.mean_radps[a] / r.sd_radps[a] : 0.0);
    }
    out << ',' << (r.bias_source ? "true" : "false") << ','
        << (r.reads_zero ? "true" : "false") << '\n';
  }
  return out.str();
}

}  // namespace mpcal::experiments
