// SPDX-License-Identifier: BSD-3-Clause
// The mounted model (M1)-(M2): its Jacobian against central differences (h =
// cbrt(eps) max(1, |p|): truncation O(h^2) and rounding O(eps/h) both ~4e-11
// relative, so 1e-7 relative catches any wrong term, which is O(1)), and the split of
// the general matrix A = T R^T back into xi and phi.
#include "estimators/model/mounting_rotation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Point {
  CalibrationModel model;
  Eigen::Vector3d phi_rad;
  Eigen::Vector3d x_f;
};

// Random models (SF 5 %, b 0.5, th 0.03 rad), rotations up to 3 deg per axis and
// inputs up to 10, from a fixed seed; plus the ideal sensor unrotated and a large
// error with a 2-degree rotation about one axis.
std::vector<Point> Points() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> points;
  for (int k = 0; k < 20; ++k) {
    ParamVector xi;
    for (int j = 0; j < 3; ++j) {
      xi[kSfX + j] = 0.05 * u(rng);
      xi[kBiasX + j] = 0.5 * u(rng);
      xi[kThetaYz + j] = 0.03 * u(rng);
    }
    const Eigen::Vector3d phi = 3.0 * kDegree * Eigen::Vector3d(u(rng), u(rng), u(rng));
    points.push_back(
        {CalibrationModel(xi), phi, 10.0 * Eigen::Vector3d(u(rng), u(rng), u(rng))});
  }
  points.push_back({CalibrationModel(), Eigen::Vector3d::Zero(), {0.0, 0.0, 9.8}});
  points.push_back(
      {LargeErrorAccelerometer(), 2.0 * kDegree * Eigen::Vector3d::UnitY(), {9.8, 0, 0}});
  return points;
}

MountedVector Stack(const Point& p) {
  MountedVector v;
  v << p.model.xi(), p.phi_rad;
  return v;
}

Eigen::Vector3d ForwardAt(const MountedVector& v, const Eigen::Vector3d& x_f) {
  return MountedForward(CalibrationModel(v.head<kNumParams>()), v.tail<3>(), x_f);
}

TEST(MountingRotation, ForwardJacobianMatchesDifferences) {
  for (const Point& p : Points()) {
    const MountedVector v = Stack(p);
    MountedJacobian numeric;
    for (int c = 0; c < kNumMountedParams; ++c) {
      const double h = std::cbrt(std::numeric_limits<double>::epsilon()) *
                       std::max(1.0, std::abs(v[c]));
      MountedVector hi = v, lo = v;
      hi[c] += h;
      lo[c] -= h;
      numeric.col(c) = (ForwardAt(hi, p.x_f) - ForwardAt(lo, p.x_f)) / (hi[c] - lo[c]);
    }
    const MountedJacobian analytic = MountedForwardJacobian(p.model, p.phi_rad, p.x_f);
    const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
    EXPECT_LE((analytic - numeric).cwiseAbs().maxCoeff(), 1e-7 * scale)
        << "analytic\n"
        << analytic << "\nnumeric\n"
        << numeric;
  }
}

// The rotation moves the reading: the rotation columns are not zero at a general input.
TEST(MountingRotation, RotationColumnsAreNotZero) {
  const Point p = Points().front();
  EXPECT_GT(MountedForwardJacobian(p.model, p.phi_rad, p.x_f).rightCols<3>().norm(), 1.0);
}

// Two triangular operations and two rotations on |x| <= 17: rounding ~ 20 eps |x|.
TEST(MountingRotation, InverseUndoesForward) {
  for (const Point& p : Points()) {
    const Eigen::Vector3d l = MountedForward(p.model, p.phi_rad, p.x_f);
    EXPECT_LE((MountedInverse(p.model, p.phi_rad, l) - p.x_f).norm(), 1e-13);
  }
}

// A = T R^T and b split back into xi and phi: Gram-Schmidt on rows of norm ~1 and
// the rotation's logarithm, rounding ~ 10 eps.
TEST(MountingRotation, SplitRecoversTheFactors) {
  for (const Point& p : Points()) {
    const Eigen::Matrix3d A = p.model.T() * MountingMatrix(p.phi_rad).transpose();
    const auto split = SplitMountedMatrix(A, p.model.bias());
    ASSERT_TRUE(split.has_value());
    EXPECT_LE((split->model.xi() - p.model.xi()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((split->phi_rad - p.phi_rad).cwiseAbs().maxCoeff(), 1e-14);
  }
}

// A flipped axis (det A < 0) and a singular A are not a sensor in a fixture.
TEST(MountingRotation, SplitRefusesFlippedAndSingularMatrices) {
  Eigen::Matrix3d flipped = Eigen::Matrix3d::Identity();
  flipped(2, 2) = -1.0;
  EXPECT_FALSE(SplitMountedMatrix(flipped, Eigen::Vector3d::Zero()).has_value());
  Eigen::Matrix3d singular = Eigen::Matrix3d::Identity();
  singular.row(2) = singular.row(0);
  EXPECT_FALSE(SplitMountedMatrix(singular, Eigen::Vector3d::Zero()).has_value());
}

}  // namespace
}  // namespace mpcal::estimators::testing
