// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The mounting rotation of a sensor in its fixture, for the known-orientation methods.
//
// The directions d of SPM and MSPM are known in the fixture's frame f (the cube's
// faces); Eq. (4) describes the sensor's own axes s. A sensor held a little rotated
// in its fixture reads the input x_s = R^T x_f, R = exp([phi]x) the rotation from the
// sensor's frame to the fixture's (x_f = R x_s) [Sola2018]:
//
//   l = T(xi) R(phi)^T x_f + b,   x_f = K d                                    (M1)
//   x_f = R(phi) T(xi)^-1 (l - b)   the calibrated output, in the fixture's frame (M2)
//
//   phi   rotation vector [rad], small (|phi| of a few degrees)
//   xi    the paper's nine of Eq. (4), of the sensor itself
//
// Order. (M1) rotates the input before the sensor's own errors act on it: T maps the
// sensor's axes to its readings, so the rotation belongs between the fixture and T,
// A = T R^T (and A^-1 = R T^-1 in (M2)).
//
// Observability. A = T R^T is a general 3 x 3 matrix with det A > 0: a lower
// triangular T with a positive diagonal (6 parameters: SF and th) times a rotation
// (3) is the LQ factorisation of A, which exists and is unique for every regular A
// (QR of A^T [GolubVanLoan2013, Sec. 5.2]; det R = +1 is det A > 0, the axes not
// flipped). So (xi, phi) and (A, b) are one parameterisation of 12 unknowns, and
//   known directions (MSPM): (M1) is linear in (A, b), 3 equations a position; the
//     six faces give 18, and the regressors [K d; 1] have the regular normal matrix
//     diag(2K^2, 2K^2, 2K^2, 6): all twelve are estimable, the rotation with them.
//     The three th of T and the three angles of phi together are A's six off-diagonal
//     degrees of freedom: without phi, MSPM puts the rotation into th (a sensor held
//     0.8 deg rotated reads as 0.8 deg of non-orthogonality, and misfits).
//   SPM reads only each face's own axis, l_j = b_j +- K A_jj, and A_jj = (1 + SF_j)
//     (R^T)_jj + (products of th and phi): phi enters at second order (|phi|^2 / 2 =
//     1e-4 at 0.8 deg), its equations cannot see it, and they are not biased by it to
//     first order. SPM does not estimate it (MSPM on the same six faces does).
//   norm methods (MPM, MMPM) read |T^-1 (l - b)| = |R T^-1 (l - b)| for every R: no
//     rotation changes the norm, so phi is not a parameter of theirs by construction.

#include <Eigen/Core>
#include <optional>

#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

// (xi, phi): the nine of Eq. (4), then phi_x, phi_y, phi_z.
inline constexpr int kNumMountedParams = kNumParams + 3;
inline constexpr int kMountingX = kNumParams;  // index of phi_x in (xi, phi)
using MountedVector = Eigen::Matrix<double, kNumMountedParams, 1>;
using MountedMatrix = Eigen::Matrix<double, kNumMountedParams, kNumMountedParams>;
using MountedJacobian = Eigen::Matrix<double, 3, kNumMountedParams>;

// R(phi) = exp([phi]x), sensor to fixture.
Eigen::Matrix3d MountingMatrix(const Eigen::Vector3d& phi_rad);

// l of (M1) for the fixture-frame input x_f.
Eigen::Vector3d MountedForward(const CalibrationModel& model,
                               const Eigen::Vector3d& phi_rad,
                               const Eigen::Vector3d& x_f);
// x_f of (M2) for the reading l.
Eigen::Vector3d MountedInverse(const CalibrationModel& model,
                               const Eigen::Vector3d& phi_rad, const Eigen::Vector3d& l);

// d l / d (xi, phi) of (M1) at fixed x_f (3 x 12): with x_s = R^T x_f,
//   d l / d xi  = ForwardJacobian(x_s)
//   d l / d phi = T [x_s]x J_r(phi)
// since exp(phi + delta) = exp(phi) exp(J_r(phi) delta) to first order, so that
// exp(phi + delta)^T x_f = (I - [J_r delta]x) x_s = x_s + [x_s]x J_r delta.
MountedJacobian MountedForwardJacobian(const CalibrationModel& model,
                                       const Eigen::Vector3d& phi_rad,
                                       const Eigen::Vector3d& x_f);

struct MountedParameters {
  CalibrationModel model;
  Eigen::Vector3d phi_rad = Eigen::Vector3d::Zero();
};

// The factors of A = T R^T (see Observability) with the bias b: the rows of A by
// Gram-Schmidt, a_0 = T_00 q_0, a_1 = T_10 q_0 + T_11 q_1, a_2 = T_20 q_0 + T_21 q_1
// + T_22 q_2 with q_k the orthonormal rows of R^T, and phi = log R. Empty when A is
// not regular with det A > 0, or T's entries break the model's invariant.
std::optional<MountedParameters> SplitMountedMatrix(const Eigen::Matrix3d& A,
                                                    const Eigen::Vector3d& b);

}  // namespace mpcal::estimators
