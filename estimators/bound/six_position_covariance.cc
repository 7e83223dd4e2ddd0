// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/bound/six_position_covariance.h"

#include <Eigen/Core>
#include <array>
#include <cstddef>

#include "estimators/internal/design_checks.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

// The face of u, 2 axis + (sign < 0), or -1 when u is at none of the six.
int FaceOf(const Eigen::Vector3d& u) {
  for (int face = 0; face < 6; ++face) {
    const double sign = face % 2 == 0 ? 1.0 : -1.0;
    if ((u - sign * Eigen::Vector3d::Unit(face / 2)).norm() <= kUnitVectorTolerance) {
      return face;
    }
  }
  return -1;
}

// The weight of visit i within its face, before normalising: N_i (equal without
// counts).
double VisitWeight(const Design& design, std::size_t i) {
  if (!design.samples.empty()) return design.samples[i];
  return design.samples_per_position > 0 ? design.samples_per_position : 1.0;
}

// p and q of every axis (the header), by face: the normalised weights of its visits.
std::optional<std::array<Eigen::VectorXd, 6>> FaceWeights(const Design& design) {
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  std::array<Eigen::VectorXd, 6> weights;
  weights.fill(Eigen::VectorXd::Zero(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const int face = FaceOf(design.directions[k]);
    if (face >= 0) weights[static_cast<std::size_t>(face)][i] = VisitWeight(design, k);
  }
  for (Eigen::VectorXd& w : weights) {
    const double sum = w.sum();
    if (!(sum > 0.0)) return std::nullopt;
    w /= sum;
  }
  return weights;
}

// x^T C y, C the design's covariance or diag(sigma^2 / N_i).
double Quadratic(const Design& design, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& y) {
  if (design.covariance) return x.dot(design.covariance->matrix() * y);
  double sum = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    sum += x[i] * y[i] * MeanVariance(design, static_cast<std::size_t>(i));
  }
  return sum;
}

}  // namespace

std::optional<ParamMatrix> SixPositionCovariance(const Design& design) {
  ValidateDesign(design);
  const auto weights = FaceWeights(design);
  if (!weights) return std::nullopt;
  const double K = design.K;
  ParamMatrix covariance = ParamMatrix::Zero();
  for (int a = 0; a < 3; ++a) {
    const Eigen::VectorXd& p = (*weights)[static_cast<std::size_t>(2 * a)];
    const Eigen::VectorXd& q = (*weights)[static_cast<std::size_t>(2 * a + 1)];
    const Eigen::VectorXd sum = p + q, difference = p - q;
    covariance(kBiasX + a, kBiasX + a) = Quadratic(design, sum, sum) / 4.0;
    covariance(kSfX + a, kSfX + a) =
        Quadratic(design, difference, difference) / (4.0 * K * K);
    const double cross = Quadratic(design, difference, sum) / (4.0 * K);
    covariance(kSfX + a, kBiasX + a) = cross;
    covariance(kBiasX + a, kSfX + a) = cross;
  }
  return covariance;
}

}  // namespace mpcal::estimators
