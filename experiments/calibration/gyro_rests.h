// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the gyroscope's calibration does at rest: the corrected reading's mean over
// each static interval the fit used, less the Earth's rate where the fit modelled
// it, which must be zero within its own noise (up to the Earth's rate where not).
//
//   m_k = w_a(g_k) - w_e,k = R T^-1 (g_k - b) - w_e,k
//                              the corrected mean of rest k, w_e,k the Earth's rate
//                              of (EARTH) or 0                           [rad/s]
//   Cov(m_k) = S (sigma_g^2 / N_k I + Cov(b)) S^T,  S = R T^-1
//   rest k reads zero when, on every axis,  |m_k| <= 3 sd(m_k) + W_E       (REST)
//   (W_E left out when w_e,k is modelled)
//
//   g_k, N_k  the gyro's mean reading (SI) and samples over rest k
//   sigma_g   the pooled white noise per sample; Cov(b) the reported (a-posteriori)
//             covariance of the bias
//   W_E       7.292115e-5 rad/s, the Earth's rate, which a gyro at rest reads and
//             the model leaves in b (its projection differs from pose to pose)
//
// Cov(g_k, b) is left out: b is a weighted mean of the rests (or rest 0 itself), so
// the covariance of their difference is less than the sum; sd(m_k) is an upper
// bound, and rest 0 under a bias fixed to it reads exactly 0.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimators/gyro/gyro_integration.h"

namespace mpcal::experiments {

inline constexpr double kRestSigmas = 3.0;  // the multiplier of (REST)

struct GyroRest {
  double start_s = 0.0, end_s = 0.0;
  int samples = 0;                                       // N_k
  Eigen::Vector3d mean_radps = Eigen::Vector3d::Zero();  // m_k
  Eigen::Vector3d sd_radps = Eigen::Vector3d::Zero();    // sd(m_k)
  bool bias_source = false;  // an interval the bias was taken from
  bool reads_zero = false;   // (REST)
};

struct GyroRestTimes {
  double start_s = 0.0, end_s = 0.0;
};

// One row per pose of `data`, in order, at the fitted model; `times` one per pose,
// `earth_rate` w_e,k of each pose, or none when the fit did not model it. Throws
// std::invalid_argument when the sizes differ.
std::vector<GyroRest> CheckGyroRests(const estimators::IntegrationData& data,
                                     const std::vector<GyroRestTimes>& times,
                                     const estimators::GyroParamVector& xi,
                                     const estimators::GyroParamMatrix& covariance,
                                     estimators::GyroBiasSource bias,
                                     const std::vector<Eigen::Vector3d>& earth_rate = {});

// rests.csv: interval, start_s, end_s, samples, mean_{x,y,z}_dps, sd_{x,y,z}_dps,
// z_{x,y,z} (m / sd), bias_source, reads_zero.
std::string GyroRestsCsv(const std::vector<GyroRest>& rests);

}  // namespace mpcal::experiments
