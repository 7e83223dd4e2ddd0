// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The time offset between a gyroscope's stream and an accelerometer's, from the
// motions between the static poses of one log. While the sensor turns about its own
// origin, the direction of the specific force, u = f / |f| (the body's up), moves as
//
//   du/dt = u x w                                                            (U)
//
// (a world-fixed vector seen in the body, R^T v with dR/dt = R [w]x). A gyroscope
// whose sample at time t reads the rate at t - d (its stream late by d seconds)
// explains (U) only when read d later, w(t) = g(t + d). Over each motion m the
// offset d_m minimises
//
//   S_m(d) = sum_k |u'_k - u_k x g(t_k + d)|^2                               (O)
//
// over the motion's samples k and the two rest samples that bound it, with
// u'_k = (u_{k+1} - u_{k-1}) / (t_{k+1} - t_{k-1}) and g linearly interpolated
// between the gyroscope's samples: first a scan in steps of 25 ms (or the median
// period, if longer) within max_offset_s, then one in periods about its best, then
// Gauss-Newton with step halving on the one unknown from the
// scan's best, with J_k = dr_k/dd = -u_k x g'(t_k + d) (g' the slope of the
// interpolation's piece).
//
// The log's offset is the mean of the d_m weighted by their information,
// w_m = sum_k |J_k|^2 / s_m^2 (s_m^2 the motion's residual variance per component),
// and its standard deviation is the motions' scatter about that mean,
//
//   sd^2 = sum_m w_m (d_m - d)^2 / ((M - 1) sum_m w_m)                       (D)
//
// [Koch1999] (the variance of unit weight from M - 1 redundancies), not the residuals'
// bound: a hand's linear acceleration, which turns f off up, and the correlation the
// difference gives the accelerometer's noise are what (U) leaves out, and the scatter
// holds them. Its interval is d +- t_{0.975, M-1} sd (Student's t, M - 1 degrees of
// freedom).
//
// A motion with no tilt (a turn about up alone leaves u still) carries no
// information and is not used; fewer than two informative motions give no offset.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <vector>

#include "estimators/gyro/integration_data.h"

namespace mpcal::estimators {

struct StreamOffset {
  double offset_s = 0.0;         // d: the gyroscope's stream late by d seconds
  double sd_s = 0.0;             // (D)
  double half_interval_s = 0.0;  // t_{0.975, M-1} sd: the 95 % interval's half width
  int motions = 0;               // M, the motions that gave a d_m
};

// t, the sample times [s]; specific_force, the accelerometer's readings corrected
// (any scale: only the direction is used); rate, the gyroscope's corrected rate
// [rad/s] with its bias removed, at the same times; rests, the static intervals in
// time order (the motions are the samples between two consecutive ones), with
// motion_used[m] false for a motion to leave out (clipped). Throws
// std::invalid_argument when the series differ in length, motion_used is not one per
// motion, or max_offset_s is not positive and finite.
std::optional<StreamOffset> EstimateStreamOffset(
    std::span<const double> t, std::span<const Eigen::Vector3d> specific_force,
    std::span<const Eigen::Vector3d> rate, std::span<const SampleRange> rests,
    const std::vector<bool>& motion_used, double max_offset_s);

// The median of the steps between consecutive times (at least two): a log's period.
double MedianPeriod(std::span<const double> t);

// The rate at every sample time t_k read d later, g(t_k + d), linearly interpolated
// between the samples (held at the first or last sample beyond the log's ends): the
// gyroscope's stream aligned with the accelerometer's.
std::vector<Eigen::Vector3d> ShiftedRate(std::span<const double> t,
                                         std::span<const Eigen::Vector3d> rate,
                                         double offset_s);

}  // namespace mpcal::estimators
