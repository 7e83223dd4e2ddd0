// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/model/estimate.h"

#include <utility>

namespace mpcal::estimators {

std::string_view StatusName(Status status) {
  switch (status) {
    case Status::kConverged:
      return "converged";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kSingularDesign:
      return "singular_design";
    case Status::kDiverged:
      return "diverged";
    case Status::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

Estimate FailedEstimate(Status status, std::string message) {
  Estimate e;
  e.status = status;
  e.message = std::move(message);
  return e;
}

}  // namespace mpcal::estimators
