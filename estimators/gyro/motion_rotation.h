// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The body's rotation over one motion by the scheme the integration method
// integrates its corrected rates with (gyro_integration.h: Q_k, RK4 on the samples'
// own times with cubic midpoints), for code that must make motions the fit closes
// exactly: a truth whose rests' gravity directions are carried onto each other by
// its own rates (experiments' recorded motion of a calibration).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

namespace mpcal::estimators {

// q(t_m), body at t_0 -> body at t_m, of the rates w_j [rad/s] at the times t_j
// [s]: p = R(q)^T u is the direction u of the start seen from the end. Throws
// std::invalid_argument for fewer than 2 samples, sizes that differ or times that
// do not increase.
Eigen::Quaterniond MotionRotation(std::span<const double> t,
                                  std::span<const Eigen::Vector3d> rate_radps);

}  // namespace mpcal::estimators
