// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/identifiability.h"

#include "estimators/base/units.h"
#include "estimators/model/calibration_model.h"

namespace mpcal::experiments {
namespace {

// Beyond these a-priori standard deviations a parameter is not determined by the
// intervals: larger than any calibration error could meaningfully be.
constexpr double kMaxScaleFactorSd = 0.1;
constexpr double kMaxBiasSdOfK = 0.1;
constexpr double kMaxAngleSdRad = 5.0 * kRadPerDeg;

}  // namespace

std::vector<std::string> UndeterminedParameters(const estimators::Crlb& bound, double K) {
  std::vector<std::string> names;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    if (!bound.estimated[j]) continue;
    const double limit = j <= estimators::kSfZ     ? kMaxScaleFactorSd
                         : j <= estimators::kBiasZ ? kMaxBiasSdOfK * K
                                                   : kMaxAngleSdRad;
    if (!bound.observable[j] || !(bound.std[j] <= limit)) {
      names.emplace_back(estimators::ParamName(j));
    }
  }
  return names;
}

std::vector<std::string> UndeterminedBeforeFit(
    estimators::Method method,
    std::span<const estimators::StaticObservation> observations, double K, double sigma) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const estimators::StaticObservation& o : observations) centroid += o.mean;
  centroid /= static_cast<double>(observations.size());
  estimators::Design d;
  d.K = K;
  d.sigma = sigma;
  for (const estimators::StaticObservation& o : observations) {
    d.directions.push_back(
        o.direction ? *o.direction : Eigen::Vector3d((o.mean - centroid).normalized()));
    d.samples.push_back(o.sample_count);
  }
  estimators::ParamVector xi = estimators::ParamVector::Zero();
  xi.segment<3>(estimators::kBiasX) = centroid;
  return UndeterminedParameters(
      estimators::ComputeCrlb(method, estimators::CalibrationModel(xi), d), K);
}

std::string ParameterList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::string UndeterminedMessage(const std::vector<std::string>& names) {
  return "the intervals do not determine " + ParameterList(names) +
         " (not estimable, or an a-priori standard deviation beyond SF 0.1, bias 0.1 K, "
         "angle 5 deg): add positions out of the plane or cone the intervals lie in";
}

}  // namespace mpcal::experiments
