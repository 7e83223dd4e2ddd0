// SPDX-License-Identifier: BSD-3-Clause
// SPM, the six-position method [Paper; Syed2007].
#include "estimators/solvers/six_position.h"

#include <array>
#include <cmath>
#include <optional>
#include <sstream>

#include "estimators/internal/observation_checks.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

// A face's reading on its own axis: the inverse-variance weighted mean over every
// observation whose known direction is sign * e_axis (a face visited more than once,
// e.g. a turntable turning both ways), and that mean's variance.
struct Face {
  double mean = 0.0;
  double variance = 0.0;
};

// The faces +x, -x, +y, -y, +z, -z (index 2 axis + (sign < 0)), in one pass: a
// direction within kUnitVectorTolerance of a face has that face's axis as its
// largest component, so each observation is compared with one face only, by squared
// distance (no square root).
std::array<std::optional<Face>, 6> FindFaces(std::span<const StaticObservation> obs) {
  std::array<double, 6> weight_sum{}, weighted_sum{};
  for (const StaticObservation& o : obs) {
    const Eigen::Vector3d& d = *o.direction;
    int axis = 0;
    d.cwiseAbs().maxCoeff(&axis);
    const double along = std::abs(d[axis]) - 1.0;  // |d - face|^2, term by term
    const double off1 = d[(axis + 1) % 3], off2 = d[(axis + 2) % 3];
    const double distance2 = along * along + off1 * off1 + off2 * off2;
    if (distance2 > kUnitVectorTolerance * kUnitVectorTolerance) continue;
    const int f = 2 * axis + (d[axis] < 0.0 ? 1 : 0);
    const double w = 1.0 / o.MeanVariance();
    weight_sum[f] += w;
    weighted_sum[f] += w * o.mean[axis];
  }
  std::array<std::optional<Face>, 6> faces;
  for (int f = 0; f < 6; ++f) {
    if (weight_sum[f] > 0.0)
      faces[f] = Face{weighted_sum[f] / weight_sum[f], 1.0 / weight_sum[f]};
  }
  return faces;
}

}  // namespace

Estimate SolveSixPosition(std::span<const StaticObservation> observations, double K) {
  if (auto bad = CheckObservations(observations, K,
                                   {.min_positions = 6, .need_directions = true})) {
    return *bad;
  }
  const std::array<std::optional<Face>, 6> faces = FindFaces(observations);
  Estimate e;
  for (int axis = 0; axis < 3; ++axis) {
    const std::optional<Face>& plus = faces[2 * axis];
    const std::optional<Face>& minus = faces[2 * axis + 1];
    if (!plus || !minus) {
      std::ostringstream m;
      m << "SPM needs the positions +"
        << "xyz"[axis] << " and -"
        << "xyz"[axis] << " among the known directions; " << (plus ? "-" : "+")
        << "xyz"[axis] << " is missing";
      return FailedEstimate(Status::kSingularDesign, m.str());
    }
    e.xi[kBiasX + axis] = 0.5 * (plus->mean + minus->mean);            // b_i
    e.xi[kSfX + axis] = (plus->mean - minus->mean) / (2.0 * K) - 1.0;  // SF_i
    // Covariance of the two linear combinations of independent means.
    const double vp = plus->variance, vq = minus->variance;
    e.covariance(kBiasX + axis, kBiasX + axis) = 0.25 * (vp + vq);
    e.covariance(kSfX + axis, kSfX + axis) = 0.25 * (vp + vq) / (K * K);
    e.covariance(kSfX + axis, kBiasX + axis) = 0.25 * (vp - vq) / K;
    e.covariance(kBiasX + axis, kSfX + axis) = 0.25 * (vp - vq) / K;
    e.estimated.set(kSfX + axis).set(kBiasX + axis);
  }
  e.status = Status::kConverged;
  return e;
}

}  // namespace mpcal::estimators
