// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Cramer-Rao bound of MSPM with the mounting rotation: (xi, phi) of
// mounting_rotation.h, Eq. (M1), from known directions in the fixture's frame.
//
//   l_i = T(xi) R(phi)^T K u_i + b + e_i,   e_i ~ N(0, s_i^2 I),  s_i^2 = sigma^2 / N_i
//   J = sum_i J_i^T J_i / s_i^2,   J_i = MountedForwardJacobian(truth, phi, K u_i)
//                                                          (3 x 12) [Kay1993, Sec. 3.9]
//
// Evaluated at the truth. White noise only (the design's covariance is refused):
// the mounted fit weights each position by 1 / s_i^2. The preconditions of the
// design are those of crlb.h (std::invalid_argument naming the field otherwise).

#include <Eigen/Core>

#include "estimators/bound/crlb.h"
#include "estimators/model/mounting_rotation.h"

namespace mpcal::estimators {

struct MountedCrlb {
  MountedMatrix fisher = MountedMatrix::Zero();      // J at the truth
  MountedMatrix covariance = MountedMatrix::Zero();  // J^-1; zero when J is singular
  MountedVector std = MountedVector::Zero();         // sqrt(diag(covariance))
  bool regular = false;  // J regular by normal_equations.h's rank test
};

MountedMatrix FisherMountedKnownOrientation(const CalibrationModel& truth,
                                            const Eigen::Vector3d& phi_rad,
                                            const Design& design);

MountedCrlb ComputeMountedCrlb(const CalibrationModel& truth,
                               const Eigen::Vector3d& phi_rad, const Design& design);

}  // namespace mpcal::estimators
