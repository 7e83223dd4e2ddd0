// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The first-order position error budget of a strapdown INS after an outage of dt,
// from the residual calibration errors of its accelerometer (a) and gyroscope (g):
// the terms of [Paper, Eq. (1)], split by error source, for the scenario of
// sim/strapdown.h (which propagates the same errors without linearisation).
//
//   dp ~ dp0 + dv0 dt + db_a dt^2/2 + db_g g dt^3/6 + dth0 g dt^2/2
//        + dA_z V dt + SF_a f dt^2/2 + SF_g dA_z V dt                  (1)
//
// Linearisation. The attitude error phi [rad] is defined by C_hat = (I + [phi]x) C.
// Residuals: dT = T(xi_hat) - T(xi) (exact in the parameters: T of Eq. (4) is affine
// in xi), db = b_hat - b. The calibrated output x_hat = T_hat^-1 (T x + b - b_hat)
// is, to first order,
//
//   df_b = -(dT_a f_b + db_a),   dw_b = -(dT_g w_b + db_g)
//   phi' = C dw_b,   dv' = phi x f_n + C df_b,   dp' = dv
//
// dropping T_hat^-1 ~ I: the dropped part is (T_hat^-1 - I)(dT x + db), a product of
// the residual with T_hat - I, so it is second order when the sensor's own errors
// count as small; relative to the budget it is of the size of |T_hat - I| (3e-3 for
// a Table 3 scale factor), and zero for the uncalibrated sensor (T_hat = I).
// dT = D + L: D diagonal (scale factor), L strictly lower (non-orthogonality).
//
// Turn (0 <= t <= T, C = Rz(W t) C_mount, dw_b constant, phi(0) = 0, A = W T):
//
//   phi0 = J C_mount dw_b,   J = int_0^T Rz(W t) dt
//        = [[sin A, -(1 - cos A), 0], [1 - cos A, sin A, 0], [0, 0, A]] / W
//   (J = 0 without a turn).
//
// Outage (C_A constant, w_b = 0 so dw'_b = -db_g; dp(0) = 0 at the fix, and the
// velocity is resolved with C_hat(T), so dv(0) = phi0 x v0):
//
//   phi(t) = phi0 + C_A dw'_b t
//   dp(dt) = phi0 x v0 dt + (phi0 x f_n + C_A df_b) dt^2/2
//            + (C_A dw'_b) x f_n dt^3/6
//
// The terms of Eq. (1) in it (dp0 = 0: the last fix is exact):
//   C_A df_b dt^2/2, from db_a       db_a dt^2/2
//   C_A df_b dt^2/2, from D_a        SF_a f dt^2/2
//   C_A df_b dt^2/2, from L_a        the angles act on f like SF; Eq. (1) has no term
//   phi0 x f_n dt^2/2 (tilt of phi0) dth0 g dt^2/2, the tilt the turn left
//   phi0 x v0 dt (heading of phi0)   dv0 dt = dA_0z V dt, and, from the gyro SF,
//                                    SF_g A V dt
//   (C_A dw'_b) x f_n dt^3/6         db_g g dt^3/6
// Two readings of the print: Eq. (1)'s last term SF_g dA_0z V dt is read with dA_0z
// as the heading change A of the turn, since a product of two errors would be second
// order; and the gyro bias term carries g (as in the digest): the Russian print
// writes db_0g dt^3/6, which is not a length.
//
// The gyro's split: phi0 is linear in dw_b = -D_g w_b - L_g w_b - db_g; the part of
// each goes to kGyroscopeScaleFactor, kGyroscopeNonOrthogonality, kGyroscopeBias, and
// the outage term (C_A dw'_b) x f_n dt^3/6 to kGyroscopeBias.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string_view>

#include "estimators/model/calibration_model.h"
#include "sim/strapdown.h"

namespace mpcal::experiments {

enum class ErrorSource : int {
  kAccelerometerBias = 0,
  kAccelerometerScaleFactor,
  kAccelerometerNonOrthogonality,
  kGyroscopeBias,
  kGyroscopeScaleFactor,
  kGyroscopeNonOrthogonality,
};
inline constexpr int kNumErrorSources = 6;

// "accelerometer_bias", "accelerometer_scale_factor", ..., "gyroscope_non_orthogonality".
std::string_view ErrorSourceName(ErrorSource source);

struct PositionErrorBudget {
  // The contribution of each source, indexed by ErrorSource; nav frame [m].
  std::array<Eigen::Vector3d, kNumErrorSources> by_source;
  Eigen::Vector3d total;  // the sum of by_source [m]

  const Eigen::Vector3d& At(ErrorSource source) const {
    return by_source[static_cast<std::size_t>(source)];
  }
};

// The first-order dp(duration_s) above, for the sensors' true parameters and their
// estimates (xi of Eq. (6), SI). The uncalibrated sensor is the estimate 0. Linear in
// the residuals estimate - truth. Cheap and allocation-free (fixed-size Eigen only):
// meant for every Monte Carlo trial. Assumes CheckNavigationScenario(scenario) has
// passed; throws std::invalid_argument if duration_s is not finite and >= 0.
PositionErrorBudget FirstOrderPositionError(const estimators::ParamVector& accel_truth,
                                            const estimators::ParamVector& accel_estimate,
                                            const estimators::ParamVector& gyro_truth,
                                            const estimators::ParamVector& gyro_estimate,
                                            const sim::NavigationScenario& scenario,
                                            double duration_s);

}  // namespace mpcal::experiments
