// SPM, the six-position method [Paper; Syed2007].
#include <array>
#include <optional>
#include <sstream>

#include "estimators/method.h"
#include "estimators/observation_checks.h"

namespace mpcal::estimators {
namespace {

constexpr double kDirectionTolerance = 1e-6;

// The index of the observation whose known direction is sign * e_axis.
std::optional<std::size_t> FindFace(std::span<const StaticObservation> obs, int axis,
                                    double sign) {
  Eigen::Vector3d face = Eigen::Vector3d::Zero();
  face[axis] = sign;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if ((*obs[i].direction - face).norm() <= kDirectionTolerance) return i;
  }
  return std::nullopt;
}

}  // namespace

Estimate SolveSixPosition(std::span<const StaticObservation> observations, double K) {
  if (auto bad = CheckObservations(observations, K,
                                   {.min_positions = 6, .need_directions = true})) {
    return *bad;
  }
  Estimate e;
  for (int axis = 0; axis < 3; ++axis) {
    const auto plus = FindFace(observations, axis, 1.0);
    const auto minus = FindFace(observations, axis, -1.0);
    if (!plus || !minus) {
      std::ostringstream m;
      m << "SPM needs the positions +"
        << "xyz"[axis] << " and -"
        << "xyz"[axis] << " among the known directions; " << (plus ? "-" : "+")
        << "xyz"[axis] << " is missing";
      return FailedEstimate(Status::kSingularDesign, m.str());
    }
    const StaticObservation& p = observations[*plus];
    const StaticObservation& q = observations[*minus];
    e.xi[kBiasX + axis] = 0.5 * (p.mean[axis] + q.mean[axis]);            // b_i
    e.xi[kSfX + axis] = (p.mean[axis] - q.mean[axis]) / (2.0 * K) - 1.0;  // SF_i
    // Covariance of the two linear combinations of independent means.
    const double vp = p.MeanVariance(), vq = q.MeanVariance();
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
