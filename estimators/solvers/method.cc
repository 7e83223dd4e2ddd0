// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/solvers/method.h"

#include <string>

namespace mpcal::estimators {

std::string_view MethodName(Method method, Reference reference) {
  switch (method) {
    case Method::kSixPosition:
      return "spm";
    case Method::kKnownOrientationLsq:
      return "mspm";
    case Method::kNorm:
      return reference == Reference::kGravity ? "mpm" : "mmpm";
  }
  return "unknown";
}

std::optional<Method> ParseMethodName(std::string_view name, Reference reference) {
  for (const Method m :
       {Method::kSixPosition, Method::kKnownOrientationLsq, Method::kNorm}) {
    if (MethodName(m, reference) == name) return m;
  }
  return std::nullopt;
}

std::string_view MountingRotationName(MountingRotation mounting) {
  return mounting == MountingRotation::kEstimate ? "estimate" : "none";
}

std::optional<std::string_view> MountingRotationRefusal(Method method) {
  switch (method) {
    case Method::kSixPosition:
      return "spm reads each face on its own axis only, where a small mounting rotation "
             "acts at second order: it cannot estimate it (mspm on the same faces does)";
    case Method::kKnownOrientationLsq:
      return std::nullopt;
    case Method::kNorm:
      return "the norm methods (mpm, mmpm) see only the magnitude of the calibrated "
             "reading, which no rotation changes: the mounting rotation is not "
             "observable by them";
  }
  return "unknown method";
}

Estimate Calibrate(Method method, std::span<const StaticObservation> observations,
                   double K, const GaussHelmertOptions& options,
                   MountingRotation mounting) {
  if (mounting == MountingRotation::kEstimate) {
    if (const auto refusal = MountingRotationRefusal(method)) {
      return FailedEstimate(Status::kInvalidInput, std::string(*refusal));
    }
    return SolveMountedKnownOrientationLsq(observations, K);
  }
  switch (method) {
    case Method::kSixPosition:
      return SolveSixPosition(observations, K);
    case Method::kKnownOrientationLsq:
      return SolveKnownOrientationLsq(observations, K, options.covariance);
    case Method::kNorm:
      return SolveGaussHelmertNorm(observations, K, options);
  }
  return FailedEstimate(Status::kInvalidInput, "unknown method");
}

}  // namespace mpcal::estimators
