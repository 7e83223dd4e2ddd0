// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/nominal_scale.h"

#include <Eigen/Eigenvalues>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/solvers/sphere_fit.h"

namespace mpcal::experiments {
namespace {

// The least variance of the interval means across their best plane, relative to the
// largest along it: 1e-3, a spread of ~3 % of the largest (the poses of a 45 deg
// cap give ~5e-2, a planar set the noise's ~(sigma / sqrt(N) / R)^2 ~ 1e-7).
constexpr double kMinOutOfPlane = 1e-3;

}  // namespace

EstimatedNominalScale EstimateNominalScale(const std::vector<LogInterval>& intervals,
                                           double gravity_mps2,
                                           const std::string& source) {
  std::vector<Eigen::Vector3d> means;
  for (const LogInterval& in : intervals) {
    if (in.used) means.push_back(in.mean);
  }
  // The fit is translation-invariant; about the means' centroid its normal
  // equations are not swamped by an ADC offset of ~10 R.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& m : means) centroid += m;
  if (!means.empty()) centroid /= static_cast<double>(means.size());
  estimators::SphereFit fit;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& m : means) {
    fit.Add(m - centroid);
    scatter.noalias() += (m - centroid) * (m - centroid).transpose();
  }
  const estimators::SphereFit::Sphere sphere = fit.Solve();
  // Noise lifts a planar set off its plane by ~sigma / sqrt(N), enough for the
  // normal equations to look determined; the spread out of the plane must be real.
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  const bool three_d = means.size() >= 4 && spread[0] >= kMinOutOfPlane * spread[2];
  if (!three_d || !sphere.determined || !sphere.radius) {
    throw ConfigError(source + ": --units counts without --nominal-scale: the " +
                      std::to_string(means.size()) +
                      " static intervals found do not determine the sphere of the "
                      "readings (four or more, not all on one plane, are needed); "
                      "give --nominal-scale S (counts per m/s^2)");
  }
  return {*sphere.radius / gravity_mps2, *sphere.radius, static_cast<int>(means.size())};
}

}  // namespace mpcal::experiments
