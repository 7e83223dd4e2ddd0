// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Designs and noise-free data for the estimator tests, built from the model alone
// (independent of sim/), so that the estimators are tested against Eq. (4) itself.
// The estimator tests are written inside mpcal::estimators::testing, so that they
// name these and the checks of test_util.h without a list of using-declarations.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "estimators/model/calibration_model.h"
#include "estimators/model/observation.h"
#include "estimators/model/position_covariance.h"

namespace mpcal::estimators::testing {

// The 26 directions of a cube: 6 faces, 12 edges, 8 corners (unit vectors).
std::vector<Eigen::Vector3d> Cube26Directions();
// The first six of Cube26Directions: +x -x +y -y +z -z.
std::vector<Eigen::Vector3d> FaceDirections();
// The eight corners (+-1, +-1, +-1)/sqrt(3).
std::vector<Eigen::Vector3d> CornerDirections();
// `count` unit vectors, uniform on the sphere, from a fixed-seed mt19937_64 (its
// output is specified by the standard; the std distributions are not, so the
// uniforms are made here): the same directions on every platform.
std::vector<Eigen::Vector3d> RandomDirections(int count, std::uint64_t seed);
// `count` equally spaced directions on the equator z = 0, from +x towards +y: a
// coplanar design (u_z = 0 at every position), the tests' singular design.
std::vector<Eigen::Vector3d> EquatorDirections(int count);

// Table 1 true values [Paper, Table 1]: SF 5e-4, b 2 mg, th 0.05 deg (accelerometer).
CalibrationModel Table1Accelerometer();
// Large errors: SF 5 %, th 2 deg, bias 50 mg (accelerometer units).
CalibrationModel LargeErrorAccelerometer();

inline constexpr double kGravity = 9.80665;  // [m/s^2]

// Exact readings l_i = T (K u_i) + b with the given per-sample sigma and count; the
// known direction is set to u_i.
std::vector<StaticObservation> NoiseFreeObservations(
    const CalibrationModel& truth, const std::vector<Eigen::Vector3d>& directions,
    double K, double sigma = 1e-3, int samples = 100);

// One trial of the Table 1 accelerometer on cube26 (sigma 4.7 mg, 4100 samples a
// position, aggregate white noise), from sim's generator with this seed and trial.
std::vector<StaticObservation> NoisyTable1Trial(std::uint64_t seed, std::uint64_t trial);

// NoiseFreeObservations of cube26 with its first edge position (index 6, after the
// six faces) read 1 % long: the faces, and so the Gauss-Helmert start, are those of
// the truth, while the least-squares answer is not, so that the iteration has steps
// to take (at exact data the face start is the answer).
std::vector<StaticObservation> Cube26WithOneEdgeOff(const CalibrationModel& truth,
                                                    double K);

// The covariance of n correlated position means, of the size of Table 1's (~1e-4
// m/s^2): a random walk's 1e-9 min(i + 1, j + 1), a common 4e-9 and a white 5e-9 on
// the diagonal [m^2/s^4].
PositionCovariance DriftLikeCovariance(int n);

}  // namespace mpcal::estimators::testing
