// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The result of one calibration fit. A failed fit is data: a Status and a message,
// never an exception or a NaN.

#include <bitset>
#include <string>
#include <string_view>

#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

enum class Status {
  kConverged,       // the solution is valid
  kMaxIterations,   // iteration cap reached before the step fell below tolerance
  kSingularDesign,  // the positions do not determine the parameters
  kDiverged,        // the iteration left the region where the model is valid
  kInvalidInput,    // too few positions, non-finite data, bad reference, ...
};
inline constexpr int kNumStatuses = 5;

// "converged", "max_iterations", "singular_design", "diverged", "invalid_input".
std::string_view StatusName(Status status);

struct Estimate {
  ParamVector xi = ParamVector::Zero();
  // Covariance of xi from the normal matrix, (A^T (B G^-1 B^T)^-1 A)^-1 for the
  // norm methods [Paper, Eq. (9)]; rows/columns of parameters not estimated are 0.
  ParamMatrix covariance = ParamMatrix::Zero();
  // Which entries of xi the method estimates (SPM leaves th at 0: not estimated).
  std::bitset<kNumParams> estimated;
  int iterations = 0;
  double final_correction = 0.0;  // max_j |Delta_j| / scale_j of the last step
  Status status = Status::kInvalidInput;
  std::string message;  // empty when converged

  bool ok() const { return status == Status::kConverged; }
};

// A failed estimate with its status and message.
Estimate FailedEstimate(Status status, std::string message);

}  // namespace mpcal::estimators
