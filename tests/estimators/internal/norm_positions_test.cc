// SPDX-License-Identifier: BSD-3-Clause
// The Gauss-Helmert position passes (norm_positions.h): the same bits from the
// baseline and the AVX2 kernels, and the sums of the equations they implement.
#include "estimators/internal/norm_positions.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

// 27 positions (not a multiple of four: a padded group) near cube26 and one more,
// each reading off the truth by up to 1e-3 K, from a fixed-seed mt19937_64.
std::vector<StaticObservation> Readings() {
  auto dirs = Cube26Directions();
  dirs.push_back(Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0);
  auto obs = NoiseFreeObservations(Table1Accelerometer(), dirs, kGravity, 0.046, 4100);
  std::mt19937_64 engine(7);
  for (StaticObservation& o : obs) {
    for (int axis = 0; axis < 3; ++axis) {
      o.mean[axis] +=
          1e-3 * kGravity * (static_cast<double>(engine() >> 11) * 0x1p-53 - 0.5);
    }
  }
  return obs;
}

struct Pass {
  ParamMatrix normal = ParamMatrix::Zero();
  ParamVector rhs = ParamVector::Zero();
};

// Two linearisations with an adjustment between them.
std::array<Pass, 2> TwoPasses(NormPositions& positions) {
  const auto obs = Readings();
  positions.Load(obs);
  const CalibrationModel model = Table1Accelerometer();
  std::array<Pass, 2> passes;
  positions.Linearize(model, kGravity, passes[0].normal, passes[0].rhs);
  ParamVector delta;
  for (int j = 0; j < kNumParams; ++j) delta[j] = 1e-5 * (j + 1);
  positions.Adjust(delta);
  positions.Linearize(model, kGravity, passes[1].normal, passes[1].rhs);
  return passes;
}

TEST(NormPositions, BaselineAndAvx2GiveTheSameBits) {
  if (!NormPositions::CpuHasAvx2()) GTEST_SKIP() << "this CPU has no AVX2";
  NormPositions baseline(/*avx2=*/false), avx2(/*avx2=*/true);
  const auto a = TwoPasses(baseline), b = TwoPasses(avx2);
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < kNumParams; ++j) {
      for (int i = j; i < kNumParams; ++i)
        EXPECT_EQ(a[k].normal(i, j), b[k].normal(i, j));
      EXPECT_EQ(a[k].rhs[j], b[k].rhs[j]);
    }
  }
}

// Against the sums formed position by position from LinearizeNormCondition at
// L = l (the first pass, w = F): each entry is a sum of 27 terms of a few roundings
// each, so they agree to ~27 x 4 u of the largest term; 1e-13 relative to the
// entry's scale sqrt(N_ii N_jj) (or sqrt(N_jj) |w| for rhs) is wide.
TEST(NormPositions, FirstPassIsTheNormalEquationsAtTheReadings) {
  NormPositions positions;
  const auto obs = Readings();
  positions.Load(obs);
  const CalibrationModel model = Table1Accelerometer();
  ParamMatrix normal;
  ParamVector rhs;
  positions.Linearize(model, kGravity, normal, rhs);
  ParamMatrix expected = ParamMatrix::Zero();
  ParamVector expected_rhs = ParamVector::Zero();
  double rhs_scale = 0.0;
  for (const StaticObservation& o : obs) {
    const NormCondition c = LinearizeNormCondition(model, o.mean, kGravity);
    const double M = o.MeanVariance() * c.B.squaredNorm();
    expected += c.A.transpose() * c.A / M;
    expected_rhs += c.A.transpose() * c.F / M;
    rhs_scale += c.F * c.F / M;
  }
  for (int j = 0; j < kNumParams; ++j) {
    for (int i = j; i < kNumParams; ++i) {
      EXPECT_NEAR(normal(i, j), expected(i, j),
                  1e-13 * std::sqrt(expected(i, i) * expected(j, j)))
          << i << "," << j;
    }
    EXPECT_NEAR(rhs[j], expected_rhs[j], 1e-13 * std::sqrt(expected(j, j) * rhs_scale))
        << j;
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
