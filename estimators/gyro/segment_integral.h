// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The integral of a gyroscope's readings over a span of samples, by the trapezoid
// on the samples' own (jittered) times:
//
//   S = int l dt ~ sum_j h_j (l_j + l_j+1) / 2 = sum_j a_j l_j,   h_j = t_j+1 - t_j
//   a_0 = h_0 / 2,  a_j = (h_j-1 + h_j) / 2,  a_m = h_m-1 / 2,  sum_j a_j = t_m - t_0
//
// Why the rate and not the rotation: the known-angle method (known_angle.h) reads
// int w dt = angle axis of a rotation about one fixed axis [Ferraris1995]; a full
// turn's rotation (what rotation_integration.h integrates) is the identity and
// says nothing of its angle, while the integral of the rate counts the turn.
//
// Discretisation error, for a rate with a bounded second derivative: each interval's
// trapezoid is off by h_j^3 w''(s_j) / 12, so
//
//   |S - int w dt| <= (t_m - t_0) h_max^2 max|w''| / 12                      (E)
//
// per axis [Hairer2006]. For uniform h and w' = 0 at both ends (a rotation between
// two rests) the h^2 term cancels (Euler-Maclaurin) and the error is O(h^4); with
// timestamp jitter (E) holds. A 360 deg turn in 4 s on the log generator's profile
// (S7) at 100 Hz: s''' = 840 u (1 - 5 u), u = tau (1 - tau), so max|s'''| = 52.5 (at
// tau = 1/2) and max|w''| = 2 pi 52.5 / D^3: (E) = 1.7e-4 rad, below the integral's
// own noise at a MEMS gyroscope's white noise (sqrt(a . a) sigma = sqrt(D / 100 Hz)
// sigma = 0.2 s sigma: 2e-3 rad at sigma = 0.01 rad/s).
//
// Noise: for readings with white noise of sigma per sample, Cov(S) = sigma^2 sum_j
// a_j^2 I, about sigma^2 h D (the integral's random walk).

#include <Eigen/Core>
#include <span>
#include <vector>

namespace mpcal::estimators {

// a_j of t (at least 2 times, strictly increasing). Throws std::invalid_argument
// otherwise.
std::vector<double> TrapezoidWeights(std::span<const double> t);

// sum_j a_j l_j; t and readings of one size.
Eigen::Vector3d TrapezoidIntegral(std::span<const double> t,
                                  std::span<const Eigen::Vector3d> readings);

}  // namespace mpcal::estimators
