// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/solvers/method.h"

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

Estimate Calibrate(Method method, std::span<const StaticObservation> observations,
                   double K, const GaussHelmertOptions& options) {
  switch (method) {
    case Method::kSixPosition:
      return SolveSixPosition(observations, K);
    case Method::kKnownOrientationLsq:
      return SolveKnownOrientationLsq(observations, K);
    case Method::kNorm:
      return SolveGaussHelmertNorm(observations, K, options);
  }
  return FailedEstimate(Status::kInvalidInput, "unknown method");
}

}  // namespace mpcal::estimators
