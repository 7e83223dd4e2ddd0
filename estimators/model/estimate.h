// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The result of one calibration fit. A failed fit is data: a Status and a message,
// never an exception or a NaN.

#include <bitset>
#include <optional>
#include <string>
#include <string_view>

#include "estimators/model/calibration_model.h"
#include "estimators/model/mounting_rotation.h"

namespace mpcal::estimators {

enum class Status {
  kConverged,       // the solution is valid
  kMaxIterations,   // iteration cap reached before the step fell below tolerance
  kSingularDesign,  // the positions do not determine the parameters
  kDiverged,        // the iteration left the region where the model is valid
  kInvalidInput,    // too few positions, non-finite data, bad reference, ...
};
inline constexpr int kNumStatuses = 5;

// The mounting rotation phi of mounting_rotation.h, as a fit estimated it.
struct MountingEstimate {
  Eigen::Vector3d phi_rad = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of phi [rad^2]
};

// "converged", "max_iterations", "singular_design", "diverged", "invalid_input".
std::string_view StatusName(Status status);

// What the covariance of a fit's estimate holds.
enum class CovarianceOutput {
  kFull,       // N^-1, the normal matrix inverted (a norm fit: at its last linearisation)
  kVariances,  // only its diagonal, the same bits, every other entry 0: for a caller
               // that reads no more (the Monte Carlo engine reads none of it), at
               // about half the inverse's products
};

struct Estimate {
  ParamVector xi = ParamVector::Zero();
  // Covariance of xi from the normal matrix, (A^T (B G^-1 B^T)^-1 A)^-1 for the
  // norm methods [Paper, Eq. (9)]; rows/columns of parameters not estimated are 0.
  ParamMatrix covariance = ParamMatrix::Zero();
  // Which entries of xi the method estimates (SPM leaves th at 0: not estimated).
  std::bitset<kNumParams> estimated;
  // The mounting rotation, when the method estimated it with xi (MSPM with
  // MountingRotation::kEstimate, method.h): xi is then the sensor's own and the
  // calibrated output is in the fixture's frame, (M2); covariance is xi's block of
  // the joint covariance of (xi, phi).
  std::optional<MountingEstimate> mounting;
  int iterations = 0;
  double final_correction = 0.0;  // max_j |Delta_j| / scale_j of the last step
  Status status = Status::kInvalidInput;
  std::string message;  // empty when converged

  bool ok() const { return status == Status::kConverged; }
};

// A failed estimate with its status and message.
Estimate FailedEstimate(Status status, std::string message);

}  // namespace mpcal::estimators
