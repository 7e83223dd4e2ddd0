// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/gyro_g_sensitivity.h"

#include <Eigen/QR>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>

namespace mpcal::experiments {
namespace {

// Double precision throughout (Boost.Math otherwise evaluates in long double).
using DoublePolicy =
    boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using ChiSquared = boost::math::chi_squared_distribution<double, DoublePolicy>;

constexpr int kColumns = 12;  // b, then G by columns: G f = sum_j f_j G e_j

// min |y - A x|^2 and whether A has full column rank.
std::optional<double> LeastResidual(const Eigen::MatrixXd& a, const Eigen::VectorXd& y) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < a.cols()) return std::nullopt;
  return (y - a * qr.solve(y)).squaredNorm();
}

}  // namespace

std::optional<GSensitivityCheck> CheckGSensitivity(
    const estimators::IntegrationData& data, const estimators::CalibrationModel& accel,
    const estimators::GyroEstimate& estimate) {
  const int n = static_cast<int>(data.poses.size());
  const estimators::GyroFrameModel model(estimate.xi);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * n, kColumns);
  Eigen::VectorXd y(3 * n);
  for (int k = 0; k < n; ++k) {
    const estimators::StaticPose& pose = data.poses[static_cast<std::size_t>(k)];
    const double w = std::sqrt(pose.samples) / data.gyroscope_sigma;
    const Eigen::Vector3d l = estimate.earth_rate.empty()
                                  ? model.paper().bias()
                                  : model.Forward(estimate.earth_rate[k]);
    const Eigen::Vector3d f = accel.Inverse(pose.accelerometer_mean);
    y.segment<3>(3 * k) = w * (pose.gyroscope_mean - l);
    a.block<3, 3>(3 * k, 0) = w * Eigen::Matrix3d::Identity();
    for (int j = 0; j < 3; ++j) {
      a.block<3, 3>(3 * k, 3 + 3 * j) = w * f[j] * Eigen::Matrix3d::Identity();
    }
  }
  if (3 * n <= kColumns) return std::nullopt;
  const std::optional<double> with_g = LeastResidual(a, y);
  const std::optional<double> bias_only = LeastResidual(a.leftCols<3>(), y);
  if (!with_g || !bias_only) return std::nullopt;
  GSensitivityCheck check;
  check.chi2 = std::max(0.0, *bias_only - *with_g);
  check.p_value = boost::math::cdf(boost::math::complement(
      ChiSquared(check.degrees_of_freedom), check.chi2));  // (GSENS)
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(y);
  for (int j = 0; j < 3; ++j) check.matrix.col(j) = x.segment<3>(3 + 3 * j);
  return check;
}

}  // namespace mpcal::experiments
