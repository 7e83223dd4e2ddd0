// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The horizontal position error of a strapdown INS after an outage, from the residual
// errors of its calibrated accelerometer and gyroscope: the full nonlinear
// propagation that checks the first-order budget of [Paper, Eq. (1)]
// (experiments/navigation/navigation_error.h).
//
// The strapdown equations as [Titterton2004] write them, reduced to the scenario.
//
// The scenario. Flat, non-rotating Earth, constant gravity g; navigation frame n =
// (x forward at the initial heading, y left, z up). At rest the specific force is
// f_n = (0, 0, g) and the gravity vector g_n = (0, 0, -g). The IMU frame b is the
// accelerometer's frame of [Paper, Eq. (4)], shared by the gyroscope, mounted with
//
//   C_mount = Ry(pitch) Rx(roll)                                   (body -> nav)
//
// 1. Turn (0 <= t <= T). Just before the outage the vehicle turns in place about the
//    vertical by A (turn_rad) at the rate W = sign(A) turn_rate_radps, T = |A| / rate:
//      C(t) = Rz(W t) C_mount,  w_b = C_mount^T (0, 0, W) (constant),
//      f_b(t) = C(t)^T f_n.
//    The INS attitude is exact at t = 0 and propagated with the calibrated gyro.
// 2. Outage start (end of the turn): the position is exact (the last fix); the
//    velocity is the known speed V (speed_mps) along the vehicle's forward axis,
//    resolved with the INS's own attitude:
//      v_hat(0) = V C_hat(T) C_mount^T e_x,   truth v(0) = V Rz(A) e_x.
// 3. Outage (0 <= t <= dt, t restarted): straight at constant V,
//      C_A = Rz(A) C_mount constant,  w_b = 0,  f_b = C_A^T f_n,
//      truth p(t) = V t Rz(A) e_x.
//    INS:  C_hat' = C_hat [w_hat_b]x,  v_hat' = C_hat f_hat_b + g_n,  p_hat' = v_hat.
//
// Calibrated outputs: x_hat = T_hat^-1 (T x + b - b_hat), i.e.
// correction.Inverse(truth.Forward(x)) [Paper, Eq. (4)], for f and for w. The
// uncalibrated sensor is the correction CalibrationModel() (identity).
// The position error is dp(dt) = p_hat(dt) - p(dt) in n [m]; its horizontal part is
// what [Paper, Eq. (1)] estimates.

#include <Eigen/Core>
#include <span>

#include "estimators/base/units.h"
#include "estimators/model/calibration_model.h"

namespace mpcal::sim {

// In SI, as everything in sim/ (a study states the angles in degrees and converts
// them once, at its boundary).
struct NavigationScenario {
  double speed_mps = 0.0;  // V, >= 0
  double turn_rad = 0.0;   // A, the heading change before the outage; any sign
  double turn_rate_radps = DegToRad(30.0);     // |W|, > 0
  double mount_roll_rad = 0.0;                 // |roll| < pi/2
  double mount_pitch_rad = 0.0;                // |pitch| < pi/2
  double gravity_mps2 = kStandardGravityMps2;  // g, > 0
};

// Throws std::invalid_argument naming the first bad field, its value and the
// constraint: every value finite, speed >= 0, turn rate > 0, |roll| and |pitch| <
// pi/2, gravity > 0. Once per study: the two error functions that follow assume it
// (StrapdownPositionErrors checks it again, FirstOrderPositionError does not).
void CheckNavigationScenario(const NavigationScenario& scenario);

// The scenario's true motion in SI, derived once (assumes a checked scenario).
struct ScenarioGeometry {
  Eigen::Matrix3d mount;              // C_mount, body -> nav
  Eigen::Matrix3d outage;             // C_A = Rz(A) C_mount, body -> nav in the outage
  Eigen::Vector3d turn_rate_b_radps;  // w_b in the turn, C_mount^T (0, 0, W)
  double turn_duration_s = 0.0;       // T = |A| / |W|; 0 without a turn
  double turn_rad = 0.0;              // A
  Eigen::Vector3d f_n_mps2;           // (0, 0, g)
  Eigen::Vector3d f_b_mps2;           // C_A^T f_n, the outage's specific force
  Eigen::Vector3d v0_n_mps;           // V Rz(A) e_x, the true velocity in the outage
};
ScenarioGeometry MakeScenarioGeometry(const NavigationScenario& scenario);

// Rz(angle): rotation about z by angle [rad], written out (its z row and column are
// exactly (0, 0, 1), which the zero tests of the budget rely on).
Eigen::Matrix3d RotationZ(double angle_rad);

// |(dp_x, dp_y)|, the horizontal part of a nav-frame error [m].
double HorizontalError(const Eigen::Vector3d& dp_n_m);

// The INS position error dp (nav frame, m) at each of `durations_s` (ascending,
// > 0, finite), written to `errors` (same size): full nonlinear kinematics of the
// scenario above, no linearisation.
//
// Turn: w_b and so w_hat_b = gyro_correction.Inverse(gyro_truth.Forward(w_b)) are
// constant, so C_hat(T) = C_mount Exp([w_hat_b]x T) exactly. Outage: w_hat_b is
// constant again, C_hat(t) = C_hat(T) Exp([w_hat_b]x t); the velocity and position
// are integrated numerically by classical RK4 with the attitude evaluated at the
// stage times, in steps of at most max_step_s that land exactly on each duration.
//
// The state integrated is the error (v_hat - v, p_hat - p) against the known truth
// (v constant, p linear in t): the same ODE shifted by a polynomial of degree 1,
// which RK4 integrates exactly, so in exact arithmetic the result is RK4 on
// (v_hat, p_hat) minus the truth. In floating point it keeps the rounding relative
// to |dp| instead of to |p| = V dt (kilometres).
//
// Integrator error: the integrand a(t) = C_hat(t) f_hat_b + g_n has
// |a^(k)| <= |w_hat_b|^k |f_hat_b|. RK4's velocity update is Simpson's rule (local
// error h^5 |a''''| / 2880), its position update integrates (h - s) a(t + s) exactly
// up to cubics (local error h^5 |a'''| / 720), so over an outage of dt
//
//   |dp_RK4 - dp| <= dt h^4 |w_hat_b|^3 |f_hat_b| / 720 (1 + dt |w_hat_b| / 8).
//
// For the uncalibrated Table 3 gyro (|w_hat_b| ~ 7.6e-3 rad/s), h = 0.05 s and
// dt = 300 s this is ~ 1.4e-11 m, below the rounding of the sum (~ 1e-16 |dp| per
// step); the tests measure the fourth order at large steps.
//
// Allocation-free. Throws std::invalid_argument for a bad scenario, a size mismatch,
// durations not ascending or not > 0, or max_step_s not > 0.
void StrapdownPositionErrors(const estimators::CalibrationModel& accel_truth,
                             const estimators::CalibrationModel& accel_correction,
                             const estimators::CalibrationModel& gyro_truth,
                             const estimators::CalibrationModel& gyro_correction,
                             const NavigationScenario& scenario,
                             std::span<const double> durations_s,
                             std::span<Eigen::Vector3d> errors, double max_step_s = 0.05);

}  // namespace mpcal::sim
