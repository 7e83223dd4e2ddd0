// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/bound/mounted_crlb.h"

#include <optional>
#include <stdexcept>

#include "estimators/internal/design_checks.h"
#include "estimators/internal/normal_equations.h"

namespace mpcal::estimators {

MountedMatrix FisherMountedKnownOrientation(const CalibrationModel& truth,
                                            const Eigen::Vector3d& phi_rad,
                                            const Design& design) {
  ValidateDesign(design);
  if (design.covariance) {
    throw std::invalid_argument(
        "Design.covariance is given: the bound with the mounting rotation is that of "
        "white noise (sigma and the sample counts)");
  }
  MountedMatrix info = MountedMatrix::Zero();
  for (std::size_t i = 0; i < design.directions.size(); ++i) {
    const MountedJacobian J =
        MountedForwardJacobian(truth, phi_rad, design.K * design.directions[i]);  // (M1)
    info.noalias() += J.transpose() * J / MeanVariance(design, i);
  }
  return info;
}

MountedCrlb ComputeMountedCrlb(const CalibrationModel& truth,
                               const Eigen::Vector3d& phi_rad, const Design& design) {
  MountedCrlb crlb;
  crlb.fisher = FisherMountedKnownOrientation(truth, phi_rad, design);
  const std::optional<MountedMatrix> inverse =
      ScaledInverse<kNumMountedParams>(crlb.fisher);
  if (!inverse) return crlb;
  crlb.regular = true;
  crlb.covariance = *inverse;
  crlb.std = crlb.covariance.diagonal().cwiseSqrt();
  return crlb;
}

}  // namespace mpcal::estimators
