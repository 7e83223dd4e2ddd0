// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the turntable's errors do to a gyroscope's scale factors, to first order: the
// prediction a Monte Carlo of the rig (rig.h) is set against.
//
// At visit i of mount k the gyroscope sees (rig.h)
//   x_i = w_i (1 + e + sigma_e z_i) v_k + W sin(lat) v_k + W cos(lat) rho_i h_i,
// and every method takes the table's nominal rate |w| for the magnitude of the input
// (the norm methods as K, the known-orientation ones as |w| d_i). Along v_k the input
// is w_i (1 + e) + W sin(lat), so the fit scales (1 + SF) by its ratio to w_i:
//
//   dSF_a = (1 + SF_a) (e + sign(w) W sin(lat) / |w|)     turning one way
//   dSF_a = (1 + SF_a) e                                   turning both ways
//
// (both ways the axial Earth rate has opposite signs relative to w_i in the pair and
// cancels). Not in it, being of second order or of zero mean: the scatter sigma_e
// (zero mean), the horizontal Earth rate (perpendicular to v_k: it changes |x_i| by
// (W cos(lat))^2 / (2 |w|), and averages over the window's turns), products such as
// e W / w, and the pose error (it turns directions, not magnitudes).

#include <Eigen/Core>

#include "sim/rig.h"

namespace mpcal::sim {

// dSF of the three axes [1] for a gyroscope with scale factors `scale_factor` [1] on a
// table of signed nominal rate `rate_radps` (!= 0) with `rig`'s errors. Throws
// std::invalid_argument for a rate of 0 or not finite.
Eigen::Vector3d FirstOrderScaleFactorError(const Eigen::Vector3d& scale_factor,
                                           const RigErrors& rig, double rate_radps);

// Whether the rig shifts the gyroscope's scale factors to first order: a rate error
// or an Earth rate.
bool ShiftsScaleFactors(const RigErrors& rig);

}  // namespace mpcal::sim
