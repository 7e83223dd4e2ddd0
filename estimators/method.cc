#include "estimators/method.h"

namespace mpcal::estimators {

std::string_view MethodName(Method method) {
  switch (method) {
    case Method::kSixPosition:
      return "spm";
    case Method::kKnownOrientationLsq:
      return "mspm";
    case Method::kNorm:
      return "mpm";
  }
  return "unknown";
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
