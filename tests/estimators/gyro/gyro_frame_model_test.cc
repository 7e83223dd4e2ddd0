// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/gyro_frame_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mpcal::estimators {
namespace {

constexpr double kEps = 0x1p-52;

// A model with every parameter non-zero; `k` varies it deterministically.
GyroParamVector Xi(int k) {
  GyroParamVector xi;
  for (int i = 0; i < kNumGyroParams; ++i) xi[i] = 0.02 * std::sin(1.7 * i + 0.9 * k);
  xi.segment<3>(kBiasX) *= 5.0;  // biases of 0.1 rad/s
  xi.tail<3>() *= 10.0;          // rotations of up to 0.2 rad
  return xi;
}

TEST(GyroFrameModel, InverseUndoesForward) {
  for (int k = 0; k < 20; ++k) {
    const GyroFrameModel model(Xi(k));
    const Eigen::Vector3d w(std::cos(k), 2.0 * std::sin(3.0 * k), -1.5 + 0.1 * k);
    // Two products with |T| ~ 1 and a rotation: a few eps of |w| (1e-14 bounds it).
    EXPECT_LT((model.Inverse(model.Forward(w)) - w).norm(), 1e-14 * w.norm()) << k;
  }
}

TEST(GyroFrameModel, WithoutRotationIsThePapersModelBitForBit) {
  const CalibrationModel paper(Xi(3).head<kNumParams>());
  const GyroFrameModel model(paper, Eigen::Vector3d::Zero());
  const Eigen::Vector3d l(0.3, -1.2, 2.5);
  EXPECT_EQ(model.Inverse(l), paper.Inverse(l));
  EXPECT_EQ(model.Forward(l), paper.Forward(l));
}

// MMPM's norm condition does not see rho: |R x| = |x|.
TEST(GyroFrameModel, RotationLeavesTheNormUnchanged) {
  const GyroParamVector xi = Xi(5);
  GyroParamVector no_rotation = xi;
  no_rotation.tail<3>().setZero();
  const Eigen::Vector3d l(0.3, -1.2, 2.5);
  EXPECT_NEAR(GyroFrameModel(xi).Inverse(l).norm(),
              GyroFrameModel(no_rotation).Inverse(l).norm(), 1e-15 * l.norm());
}

// Central differences, h = cbrt(eps) max(1, |xi_j|), error ~ eps^(2/3) = 3.7e-11 of
// the scale: 1e-8 is the house tolerance for analytic Jacobians.
TEST(GyroFrameModel, InverseJacobianMatchesCentralDifferences) {
  for (int k = 0; k < 20; ++k) {
    const GyroParamVector xi = Xi(k);
    const Eigen::Vector3d l(std::sin(k), 1.0 - 0.2 * k, 0.5 * std::cos(2.0 * k));
    const GyroJacobian analytic = GyroFrameModel(xi).InverseJacobianParams(l);
    for (int j = 0; j < kNumGyroParams; ++j) {
      const double h = std::cbrt(kEps) * std::max(1.0, std::abs(xi[j]));
      GyroParamVector plus = xi, minus = xi;
      plus[j] += h;
      minus[j] -= h;
      const Eigen::Vector3d fd =
          (GyroFrameModel(plus).Inverse(l) - GyroFrameModel(minus).Inverse(l)) /
          (plus[j] - minus[j]);
      EXPECT_LT((fd - analytic.col(j)).norm(), 1e-8 * std::max(1.0, l.norm()))
          << "point " << k << ", " << GyroParamName(j);
    }
  }
}

TEST(GyroFrameModel, RejectsANonFiniteRotationByName) {
  GyroParamVector xi = Xi(1);
  xi[kRhoX + 1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(GyroFrameModel::Admits(xi));
  try {
    GyroFrameModel model(xi);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rho_y"), std::string::npos) << e.what();
  }
  EXPECT_EQ(GyroParamName(kRhoX + 2), "rho_z");
  EXPECT_EQ(GyroParamName(kBiasX), "b_x");
}

}  // namespace
}  // namespace mpcal::estimators
