// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The gyroscope by rotations of known angle [Ferraris1995], as imucal takes it: the
// sensor in a cube fixture turned about each of the fixture's axes by a known angle
// (a full turn by default) between two rests, and held still on its faces.
//
// Model: (G) of gyro_frame_model.h with the fixture's frame f for the
// accelerometer's, the same twelve parameters as the integration method's:
//
//   l = T(xi) R(rho)^T w_f + b = A w_f + b,   A = T R^T                      (G)
//
// Why T R and not T alone: the turns' axes are known in the fixture's frame, and a
// gyroscope held rotated in it reads a turn about e_x on its y and z too. A is then
// a general matrix (det A > 0), which the three zeros above T's diagonal cannot
// hold: without rho the rotation would land in th and misfit, as MSPM's does
// without its mounting rotation (mounting_rotation.h). T R^T is A's LQ factorisation
// (SplitMountedMatrix), unique, so the nine of Eq. (4) keep their meaning and rho
// is the gyroscope's rotation into the fixture's frame.
//
// Data: rests, and rotations each between two rests, its samples from the last of
// the rest before to the first of the rest after (so its rate starts and ends at 0):
//
//   rest k      m_k = b + e_k,   Cov(e_k) = sigma^2 / N_k I                 (REST)
//   rotation i  S_i = theta_i A e_c(i) + D_i b + e_i,                        (ROT)
//               Cov(e_i) = sigma^2 W_i I,  W_i = sum_j a_j^2
//
//   m_k      mean of the N_k readings of rest k                      [rad/s]
//   S_i      trapezoid integral of the raw readings (segment_integral.h) [rad]
//   D_i      t_m - t_0 of the segment: the bias integrates over it    [s]
//   theta_i  the known signed angle about fixture axis c(i) [rad]: int w_f dt =
//            theta e_c for a turn about that one fixed axis
//   sigma    white noise per sample [rad/s]; a_j the trapezoid's weights
//
// No Earth rate: a rest reads b (the 7.3e-5 rad/s of the Earth, below a MEMS
// gyroscope's resolution, is not modelled, as imucal does not), and a turn of D s
// picks up D A w_E (2.9e-4 rad, 5e-5 of a turn, in 4 s).
//
// Fit. (REST) and (ROT) are linear in p = (A e_x, A e_y, A e_z, b), y = H p + e, and
// the same four regressors (theta e_c, D) or (0, 0, 0, 1) act on each of the three
// output axes, so each axis r is one weighted least squares of four unknowns with
// the 4 x 4 normal matrix N = sum_o h_o h_o^T / v_o (v_o: sigma^2 W_i or sigma^2 / N_k):
//
//   P_r = N^-1 sum_o h_o y_o,r / v_o,   Cov(P_r) = N^-1,   rows independent    (LS)
//
// exact for this linear Gaussian model: (LS) is efficient and Cov its Cramer-Rao
// bound [Kay1993, Thm. 4.1] from these data, the same for every reading (a design
// property, KnownAngleBound). The bias comes from the rests; with turns in both
// senses about an axis the turns also see it ((ROT) of +theta and -theta sum to
// (D_+ + D_-) b), and (LS) weighs both. One sense per axis: the nine (ROT) rows hold A
// alone, and the error of b enters each column of A as -D_i db / theta_i.
//
// Parameters: (A, b) -> (xi, rho) by SplitMountedMatrix, and
//
//   Cov(xi_g) = J^-1 Cov(p) J^-T,   J = d p / d xi_g                         (J)
//
// J's rows of A e_c: MountedForwardJacobian at x_f = e_c less its bias columns; of
// b: the identity on b. An invertible reparametrisation carries the bound by its
// Jacobian [Kay1993, Sec. 3.8], so (J) is the bound of xi_g.
//
// Misfit: sigma0^2 = sum_o |y_o - h_o^T P|^2 / v_o / (m - 12), m = 3 (rests +
// rotations). With one turn per axis the rotations' rows are fitted exactly and
// sigma0 tests the rests against one b; turns in both senses add 3 rows per axis.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimators/gyro/gyro_frame_model.h"
#include "estimators/gyro/gyro_integration.h"

namespace mpcal::estimators {

struct GyroRestMean {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // m_k [rad/s]
  int samples = 0;                                 // N_k >= 1
};

struct KnownAngleRotation {
  std::vector<double> t;                  // [s], strictly increasing, >= 2 samples
  std::vector<Eigen::Vector3d> readings;  // [rad/s] at t
  int axis = 0;                           // c: 0, 1, 2 for the fixture's x, y, z
  double angle_rad = 0.0;                 // theta, signed (right hand about e_c), != 0
};

struct KnownAngleData {
  std::vector<GyroRestMean> rests;
  std::vector<KnownAngleRotation> rotations;
  double gyroscope_sigma = 0.0;  // per-sample white noise [rad/s], > 0
};

// Throws std::invalid_argument naming the field: a rotation with fewer than 2
// samples, sizes that differ, times that do not increase, an axis outside 0..2, an
// angle not finite or 0; a rest with N_k < 1; a non-finite mean or reading; sigma
// not finite and > 0.
void ValidateKnownAngleData(const KnownAngleData& data);

// The fit (LS) and (J). kSingularDesign when the data do not determine p (an axis
// without a rotation, or no rest and no axis turned both ways), naming the axis;
// kInvalidInput when A is not regular with det A > 0 (an angle of the wrong sign).
// GyroEstimate::covariance is (J), variance_factor sigma0^2, residuals m,
// iterations 0. Throws what ValidateKnownAngleData throws.
GyroEstimate CalibrateGyroByKnownAngles(const KnownAngleData& data);

// The bound (J) of xi_g at `truth` for the design of `data` (its times, sample
// counts, axes, angles and sigma; the readings are not read). Throws what
// ValidateKnownAngleData throws, and std::invalid_argument "design: ..." when the
// design does not determine p.
GyroParamMatrix KnownAngleBound(const KnownAngleData& data, const GyroFrameModel& truth);

// d p / d xi_g of (J) at `model`: rows 3 c + r the entry (r, c) of A, 9 + r b_r.
GyroParamMatrix KnownAngleJacobian(const GyroFrameModel& model);

// Each observation's misfit at `model` against its noise: rests first, then the
// rotations, in the order of data. chi2 = |y - E y|^2 / v, 3 degrees of freedom
// under the model before the fit (at the estimate the sum over all is m - 12 on
// average; a rotation alone on its axis is fitted exactly, chi2 0).
struct KnownAngleResidual {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  // y - E y [rad/s | rad]
  double variance = 0.0;                        // v, per axis
  double chi2 = 0.0;
};
std::vector<KnownAngleResidual> KnownAngleResiduals(const KnownAngleData& data,
                                                    const GyroFrameModel& model);

}  // namespace mpcal::estimators
