// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/navigation/navigation_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/strapdown.h"

// Counts every call of the C allocator, to check that the budget and the strapdown
// allocate nothing; skipped under AddressSanitizer.
#include "tests/counting_allocator.h"

namespace mpcal::experiments {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using estimators::CalibrationModel;
using estimators::ParamVector;
using enum ErrorSource;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.80665;

ParamVector Params(const Vector3d& sf, const Vector3d& bias, const Vector3d& theta) {
  ParamVector xi;
  xi << sf, bias, theta;
  return xi;
}
// xi with only the scale factors, the biases or the angles non-zero.
ParamVector ScaleFactors(const Vector3d& sf) {
  return Params(sf, Vector3d::Zero(), Vector3d::Zero());
}
ParamVector Biases(const Vector3d& bias) {
  return Params(Vector3d::Zero(), bias, Vector3d::Zero());
}
ParamVector Angles(const Vector3d& theta) {
  return Params(Vector3d::Zero(), Vector3d::Zero(), theta);
}

sim::NavigationScenario Level(double speed_mps = 0.0, double turn_deg = 0.0) {
  sim::NavigationScenario s;
  s.speed_mps = speed_mps;
  s.turn_rad = DegToRad(turn_deg);
  return s;
}

sim::NavigationScenario TiltedTurning() {
  sim::NavigationScenario s = Level(20.0, 90.0);
  s.mount_roll_rad = DegToRad(10.0);
  s.mount_pitch_rad = DegToRad(-5.0);
  return s;
}

// A true sensor with T = I and non-zero biases: the budget's residuals are then
// estimate - truth with nothing else first order in them (a truth with T != I adds
// (T_hat^-1 - I)(dT x + db), first order in the residual times |T - I|, which the
// budget neglects; see its header).
ParamVector TruthWithBiasOnly(double bias) {
  return Biases(Vector3d(1.0, -0.5, 0.75) * bias);
}
const ParamVector kAccelTruth = TruthWithBiasOnly(1e-2);
const ParamVector kGyroTruth = TruthWithBiasOnly(1e-3);

// dp of the strapdown at one duration, for parameter vectors.
Vector3d Strapdown(const ParamVector& accel_truth, const ParamVector& accel_estimate,
                   const ParamVector& gyro_truth, const ParamVector& gyro_estimate,
                   const sim::NavigationScenario& scenario, double duration_s) {
  const std::array<double, 1> durations = {duration_s};
  std::array<Vector3d, 1> errors;
  sim::StrapdownPositionErrors(
      CalibrationModel(accel_truth), CalibrationModel(accel_estimate),
      CalibrationModel(gyro_truth), CalibrationModel(gyro_estimate), scenario, durations,
      errors);
  return errors[0];
}

// Expects every source but `only` to be exactly zero, and the total to be `only`'s.
void ExpectOnlySource(const PositionErrorBudget& budget, ErrorSource only) {
  for (int k = 0; k < kNumErrorSources; ++k) {
    const auto source = static_cast<ErrorSource>(k);
    if (source != only) {
      EXPECT_TRUE(budget.At(source).isZero(0.0)) << ErrorSourceName(source);
    }
  }
  EXPECT_EQ(budget.total, budget.At(only));
}

TEST(NavigationErrorTest, AccelerometerBiasAlone) {
  const double db = 1e-3, dt = 60.0;  // [m/s^2], [s]
  const ParamVector estimate = kAccelTruth + Biases(Vector3d(db, 0, 0));
  const PositionErrorBudget budget =
      FirstOrderPositionError(kAccelTruth, estimate, kGyroTruth, kGyroTruth, Level(), dt);
  // The calibration removes db too much: the INS sees -db along x, Eq. (1)'s
  // db_a dt^2/2 with that sign.
  const Vector3d expected(-db * dt * dt / 2.0, 0.0, 0.0);
  EXPECT_LT((budget.At(kAccelerometerBias) - expected).norm(), 1e-15 * expected.norm());
  ExpectOnlySource(budget, kAccelerometerBias);
  const Vector3d strapdown =
      Strapdown(kAccelTruth, estimate, kGyroTruth, kGyroTruth, Level(), dt);
  EXPECT_LT((strapdown - expected).norm(), 1e-6 * expected.norm());
}

TEST(NavigationErrorTest, GyroscopeBiasAboutY) {
  // db about y, estimated too large: the INS believes it turns at -db about y, its
  // attitude Ry(-db t), so it resolves gravity's reaction g Ry(-db t) e_z =
  // g (-sin(db t), 0, cos(db t)): a backward acceleration -g db t, dp_x = -g db t^3/6.
  const double db = 1e-6, dt = 300.0;  // db t = 3e-4 rad: linear to (db t)^2/20
  const ParamVector estimate = kGyroTruth + Biases(Vector3d(0, db, 0));
  const PositionErrorBudget budget = FirstOrderPositionError(
      kAccelTruth, kAccelTruth, kGyroTruth, estimate, Level(), dt);
  const Vector3d expected(-kG * db * dt * dt * dt / 6.0, 0.0, 0.0);
  // The residual estimate - truth is db up to the rounding of the truth's bias:
  // eps |b| / db ~ 1e-13 relative.
  EXPECT_LT((budget.At(kGyroscopeBias) - expected).norm(), 1e-12 * expected.norm());
  ExpectOnlySource(budget, kGyroscopeBias);
  // Horizontal only: the vertical error -g db^2 t^4/24 (3e-3 m here) is second order.
  const Vector3d strapdown =
      Strapdown(kAccelTruth, kAccelTruth, kGyroTruth, estimate, Level(), dt);
  EXPECT_LT((strapdown - expected).head<2>().norm(), 1e-6 * expected.norm());
}

TEST(NavigationErrorTest, GyroscopeScaleFactorInATurnGivesCrossTrack) {
  // SF_z estimated too large by ds: the INS under-measures the turn by ds A and flies
  // off at that heading error: cross-track -ds A V dt (to the right of the track),
  // Eq. (1)'s SF_g A V dt, no along-track part and no tilt (level mount).
  const double ds = 1e-4, speed = 10.0, turn_deg = 90.0, dt = 60.0;
  const sim::NavigationScenario scenario = Level(speed, turn_deg);
  const ParamVector estimate = kGyroTruth + ScaleFactors(Vector3d(0, 0, ds));
  const PositionErrorBudget budget = FirstOrderPositionError(
      kAccelTruth, kAccelTruth, kGyroTruth, estimate, scenario, dt);
  const Matrix3d heading = sim::RotationZ(turn_deg * kDeg);
  const Vector3d along = heading.col(0), left = heading.col(1);
  const Vector3d& dp = budget.At(kGyroscopeScaleFactor);
  const double expected_left = -ds * turn_deg * kDeg * speed * dt;
  EXPECT_NEAR(dp.dot(left), expected_left, 1e-14 * std::abs(expected_left));
  EXPECT_NEAR(dp.dot(along), 0.0, 1e-14 * std::abs(expected_left));
  EXPECT_NEAR(dp.z(), 0.0, 1e-14 * std::abs(expected_left));
  ExpectOnlySource(budget, kGyroscopeScaleFactor);
  // The strapdown's heading error is -A ds / (1 + ds) (the T_hat^-1 factor) and it
  // turns v by sin, not by the angle: equal to a relative ~ ds.
  const Vector3d strapdown =
      Strapdown(kAccelTruth, kAccelTruth, kGyroTruth, estimate, scenario, dt);
  EXPECT_LT((strapdown - dp).norm(), 2.0 * ds * dp.norm());
}

TEST(NavigationErrorTest, AccelerometerNonOrthogonalityNeedsATiltedMount) {
  const double dt = 60.0;
  const Vector3d dtheta(2e-4, -1e-4, 3e-4);  // (th_yz, th_zy, th_zx) [rad]
  const ParamVector estimate = kAccelTruth + Angles(dtheta);
  // Tilted: dp = C_A (-L f_b) dt^2/2 with L of Eq. (4), written out here.
  const sim::NavigationScenario tilted = TiltedTurning();
  const sim::ScenarioGeometry geo = sim::MakeScenarioGeometry(tilted);
  Matrix3d L;
  L << 0, 0, 0, -dtheta[0], 0, 0, dtheta[1], -dtheta[2], 0;
  const Vector3d expected = geo.outage * (-L * geo.f_b_mps2) * (dt * dt / 2.0);
  const PositionErrorBudget budget_tilted =
      FirstOrderPositionError(kAccelTruth, estimate, kGyroTruth, kGyroTruth, tilted, dt);
  EXPECT_GT(expected.norm(), 1e-3);
  EXPECT_LT((budget_tilted.At(kAccelerometerNonOrthogonality) - expected).norm(),
            1e-14 * expected.norm());
  ExpectOnlySource(budget_tilted, kAccelerometerNonOrthogonality);
  // Level (turned, moving): f_b = (0, 0, g) and the z column of the strictly lower L
  // is 0, so the term is exactly zero.
  const PositionErrorBudget budget_level = FirstOrderPositionError(
      kAccelTruth, estimate, kGyroTruth, kGyroTruth, Level(15.0, 45.0), dt);
  EXPECT_EQ(budget_level.At(kAccelerometerNonOrthogonality), Vector3d::Zero());
}

// Residuals of the size a calibration leaves (SF 1e-4, bias_a 1e-3 m/s^2, theta
// 1e-4 rad, bias_g 1e-4 rad/s), each entry of magnitude uniform in [0.5, 1] of that
// size and random sign, from the raw bits of a seeded std::mt19937_64 (whose
// sequence the standard fixes, unlike that of its distributions).
struct Residuals {
  ParamVector accel, gyro;
};
Residuals CalibratedResiduals(std::mt19937_64& rng) {
  const auto draw = [&rng](double size) {
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;  // [0, 1)
    const double sign = (rng() >> 63) ? 1.0 : -1.0;
    return sign * size * (0.5 + 0.5 * u);
  };
  Residuals r;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const bool bias = j >= estimators::kBiasX && j <= estimators::kBiasZ;
    r.accel[j] = draw(bias ? 1e-3 : 1e-4);
    r.gyro[j] = draw(1e-4);
  }
  return r;
}

TEST(NavigationErrorTest, SourcesAddUpAndSeparate) {
  std::mt19937_64 rng(20240611);
  const Residuals r = CalibratedResiduals(rng);
  const double dt = 60.0;
  const PositionErrorBudget full =
      FirstOrderPositionError(kAccelTruth, kAccelTruth + r.accel, kGyroTruth,
                              kGyroTruth + r.gyro, TiltedTurning(), dt);
  Vector3d sum = Vector3d::Zero();
  for (const Vector3d& term : full.by_source) sum += term;
  EXPECT_LT((full.total - sum).norm(), 1e-14 * full.total.norm());
  // The budget is linear in the residuals and each source owns three of them: the
  // budget of one source's three alone is that source's entry.
  const int first[kNumErrorSources] = {estimators::kBiasX,   estimators::kSfX,
                                       estimators::kThetaYz, estimators::kBiasX,
                                       estimators::kSfX,     estimators::kThetaYz};
  for (int k = 0; k < kNumErrorSources; ++k) {
    ParamVector da = ParamVector::Zero(), dg = ParamVector::Zero();
    ParamVector& d = k < 3 ? da : dg;
    d.segment<3>(first[k]) = (k < 3 ? r.accel : r.gyro).segment<3>(first[k]);
    const PositionErrorBudget alone = FirstOrderPositionError(
        kAccelTruth, kAccelTruth + da, kGyroTruth, kGyroTruth + dg, TiltedTurning(), dt);
    const auto source = static_cast<ErrorSource>(k);
    EXPECT_GT(full.At(source).norm(), 0.0) << ErrorSourceName(source);
    EXPECT_LT((alone.total - full.At(source)).norm(), 1e-13 * full.At(source).norm())
        << ErrorSourceName(source);
  }
}

// The remainder of the linearisation is second order in the residuals. Dropped:
// products of two residuals through T_hat^-1 = I - dT + dT^2 - ... (dT df, dT dw),
// the attitude error's second order (C_hat = Exp([phi]x) C, not (I + [phi]x) C:
// [phi]x^2 v0 dt, [phi]x^2 f_n dt^2/2, and the turn's phi0 not being a plain
// integral once C_hat departs from C), and phi x C df_b dt^2/2. So the horizontal
// d(s) = |dp_strapdown(s r) - dp_first(s r)| ~ c s^2 and d(s)/d(s/2) -> 4. The
// vertical channel is compared neither here nor in Eq. (1): its error is all second
// order (g |phi_horizontal|^2 / 2 integrated, ~ 30 m at 300 s here).
TEST(NavigationErrorTest, RemainderIsSecondOrderAtCalibratedResiduals) {
  std::mt19937_64 rng(7);
  const sim::NavigationScenario scenario = TiltedTurning();
  const auto remainder = [&](const Residuals& r, double scale, double dt) {
    const ParamVector a = kAccelTruth + scale * r.accel, g = kGyroTruth + scale * r.gyro;
    const Vector3d first =
        FirstOrderPositionError(kAccelTruth, a, kGyroTruth, g, scenario, dt).total;
    const Vector3d full = Strapdown(kAccelTruth, a, kGyroTruth, g, scenario, dt);
    return std::pair{(full - first).head<2>().norm(), first.head<2>().norm()};
  };
  for (int draw = 0; draw < 5; ++draw) {
    const Residuals r = CalibratedResiduals(rng);
    for (const double dt : {10.0, 60.0, 300.0}) {
      const auto [d1, size] = remainder(r, 1.0, dt);
      const auto [d2, unused] = remainder(r, 0.5, dt);
      EXPECT_GE(d1 / d2, 3.5) << "draw " << draw << ", dt " << dt;
      EXPECT_LE(d1 / d2, 4.5) << "draw " << draw << ", dt " << dt;
      // Relative to |dp| the remainder is O(e), e = |db_g| dt the attitude error the
      // outage accumulates: its leading part, the horizontal phi_h phi_z g / 2 of
      // [phi]x^2 f_n, is ~ e/4. Measured (5 draws): d/|dp| = 2.3e-4 to 5.4e-4 at
      // 10 s, 1.0e-3 to 1.7e-3 at 60 s, 3.7e-3 to 7.9e-3 at 300 s (0.1 to 0.4 of e);
      // d(1)/d(1/2) = 3.9995 to 4.0026.
      const double e = r.gyro.segment<3>(estimators::kBiasX).norm() * dt;
      EXPECT_LT(d1, e * size) << "draw " << draw << ", dt " << dt;
    }
  }
}

// The uncalibrated sensor (estimate 0) with errors of one SD of [Paper, Table 3],
// 300 s: the first order's horizontal error against the strapdown's.
double UncalibratedRelativeError(const Vector3d& gyro_bias_dps) {
  const ParamVector accel =
      Params(Vector3d(3.3e-3, -3.3e-3, 2e-3), Vector3d(-2.0, -1.0, 0.5) * 1e-3 * kG,
             Vector3d(0.1, 0.05, -0.02) * kDeg);
  const ParamVector gyro = Params(Vector3d(3.3e-3, -2e-3, 3.3e-3), gyro_bias_dps * kDeg,
                                  Vector3d(0.02, -0.02, 0.01) * kDeg);
  const ParamVector none = ParamVector::Zero();
  const double dt = 300.0;
  const Vector3d first =
      FirstOrderPositionError(accel, none, gyro, none, TiltedTurning(), dt).total;
  const Vector3d full = Strapdown(accel, none, gyro, none, TiltedTurning(), dt);
  return (full - first).head<2>().norm() / full.head<2>().norm();
}

TEST(NavigationErrorTest, UncalibratedTableThreeIsBeyondFirstOrder) {
  // Gyro bias (0.25, -0.25, 0.2) deg/s, 0.37 deg/s horizontal in the outage: the INS
  // tilts by ~110 deg in 300 s and the horizontal error no longer grows as Eq. (1)'s
  // dt^3 (measured: strapdown 2.36e5 m, first order 2.89e5 m, 36 % apart).
  EXPECT_GT(UncalibratedRelativeError(Vector3d(0.25, -0.25, 0.2)), 0.1);
  // 0.25 deg/s on one axis alone tilts by ~75 deg, yet the first order is only ~10 %
  // off: the tilt's horizontal error is g (x - sin x) / w^2 against g x^3 / (6 w^2),
  // x = w dt = 1.31 rad, i.e. 1 - 6 (x - sin x) / x^3 = 8.2 % low (measured with the
  // other sources: strapdown 1.80e5 m, first order 1.96e5 m, 9.6 % apart). The
  // expansion's error grows as x^2/20, slowly, even at large angles.
  const double one_axis = UncalibratedRelativeError(Vector3d(0.25, 0.0, 0.0));
  EXPECT_GT(one_axis, 0.05);
  EXPECT_LT(one_axis, 0.15);
}

// The budget is the derivative of the strapdown in the residuals at zero: central
// differences, 18 residuals x 3 durations. Steps 1e-6 of each parameter's unit scale
// (SF, theta: 1; bias_a: g; bias_g: 1 rad/s); truncation (h^2 f''') is ~ (1e-6 x
// 300 s)^2 relative for the gyro bias, rounding ~ 1e-10 m / 1e-6.
TEST(NavigationErrorTest, BudgetIsTheStrapdownJacobian) {
  const sim::NavigationScenario scenario = TiltedTurning();
  for (const double dt : {10.0, 60.0, 300.0}) {
    for (int column = 0; column < 2 * estimators::kNumParams; ++column) {
      const bool gyro = column >= estimators::kNumParams;
      const int j = column % estimators::kNumParams;
      const bool accel_bias = !gyro && j >= estimators::kBiasX && j <= estimators::kBiasZ;
      const double h = 1e-6 * (accel_bias ? kG : 1.0);
      ParamVector step = ParamVector::Zero();
      step[j] = h;
      const ParamVector da = gyro ? ParamVector::Zero() : step;
      const ParamVector dg = gyro ? step : ParamVector::Zero();
      const Vector3d plus = Strapdown(kAccelTruth, kAccelTruth + da, kGyroTruth,
                                      kGyroTruth + dg, scenario, dt);
      const Vector3d minus = Strapdown(kAccelTruth, kAccelTruth - da, kGyroTruth,
                                       kGyroTruth - dg, scenario, dt);
      const Vector3d numeric = (plus - minus) / (2.0 * h);
      const Vector3d analytic =
          FirstOrderPositionError(kAccelTruth, kAccelTruth + da, kGyroTruth,
                                  kGyroTruth + dg, scenario, dt)
              .total /
          h;
      EXPECT_GT(analytic.norm(), 0.0);
      EXPECT_LT((numeric - analytic).norm(), 1e-5 * analytic.norm())
          << (gyro ? "gyro " : "accel ") << estimators::ParamName(j) << ", dt " << dt;
    }
  }
}

TEST(NavigationErrorTest, NeitherBudgetNorStrapdownAllocates) {
#if !defined(MPCAL_COUNTS_ALLOCATIONS)
  GTEST_SKIP() << "AddressSanitizer replaces the allocator";
#else
  std::mt19937_64 rng(3);
  const Residuals r = CalibratedResiduals(rng);
  const sim::NavigationScenario scenario = TiltedTurning();
  const CalibrationModel at(kAccelTruth), ae(kAccelTruth + r.accel), gt(kGyroTruth),
      ge(kGyroTruth + r.gyro);
  const std::array<double, 3> durations = {10.0, 60.0, 300.0};
  std::array<Vector3d, 3> errors;
  double checksum = 0.0;
  const long before = g_allocations.load();
  for (const double dt : durations) {
    checksum +=
        FirstOrderPositionError(kAccelTruth, ae.xi(), kGyroTruth, ge.xi(), scenario, dt)
            .total.norm();
  }
  sim::StrapdownPositionErrors(at, ae, gt, ge, scenario, durations, errors);
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  // The guard: the counter sees an allocation (volatile, so that it is not elided).
  void* volatile p = std::malloc(16);
  std::free(p);
  EXPECT_EQ(g_allocations.load() - after, 1);
  EXPECT_TRUE(std::isfinite(checksum + errors[2].norm()));
#endif
}

TEST(NavigationErrorTest, NamesAndPreconditions) {
  EXPECT_EQ(ErrorSourceName(kAccelerometerBias), "accelerometer_bias");
  EXPECT_EQ(ErrorSourceName(kAccelerometerScaleFactor), "accelerometer_scale_factor");
  EXPECT_EQ(ErrorSourceName(kAccelerometerNonOrthogonality),
            "accelerometer_non_orthogonality");
  EXPECT_EQ(ErrorSourceName(kGyroscopeBias), "gyroscope_bias");
  EXPECT_EQ(ErrorSourceName(kGyroscopeScaleFactor), "gyroscope_scale_factor");
  EXPECT_EQ(ErrorSourceName(kGyroscopeNonOrthogonality), "gyroscope_non_orthogonality");
  EXPECT_THROW(ErrorSourceName(static_cast<ErrorSource>(6)), std::invalid_argument);
  const ParamVector z = ParamVector::Zero();
  for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    try {
      FirstOrderPositionError(z, z, z, z, Level(), bad);
      ADD_FAILURE() << "duration " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos);
    }
  }
  // Zero duration: nothing has happened yet.
  EXPECT_EQ(
      FirstOrderPositionError(z, kAccelTruth, z, kGyroTruth, TiltedTurning(), 0.0).total,
      Vector3d::Zero());
}

}  // namespace
}  // namespace mpcal::experiments
