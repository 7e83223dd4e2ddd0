// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The four calibration methods of [Paper] and the solver each uses: one header per
// solver (six_position.h, known_orientation_lsq.h, gauss_helmert.h); this one names
// the methods and dispatches to them.

#include <optional>
#include <span>
#include <string_view>

#include "estimators/model/estimate.h"
#include "estimators/model/observation.h"
#include "estimators/solvers/gauss_helmert.h"
#include "estimators/solvers/known_orientation_lsq.h"
#include "estimators/solvers/six_position.h"

namespace mpcal::estimators {

enum class Method {
  kSixPosition,          // SPM: closed form from the six +-axis positions
  kKnownOrientationLsq,  // MSPM: linear least squares, known directions
  kNorm,                 // MPM / MMPM: Gauss-Helmert on the norm condition
};

// The reference of the norm method: gravity (MPM) or a turntable rate (MMPM). The
// solver is the same; only the paper's name of the method differs.
enum class Reference { kGravity, kTurntableRate };

// The paper's name of `method` with that reference: "spm", "mspm", and "mpm"
// (gravity) or "mmpm" (turntable) for the norm method.
std::string_view MethodName(Method method, Reference reference = Reference::kGravity);

// The method a name stands for, with that reference: "spm", "mspm", and the norm
// method's name for it ("mpm" with gravity, "mmpm" with a turntable). Empty for any
// other text, including the other reference's name of the norm method.
std::optional<Method> ParseMethodName(std::string_view name, Reference reference);

// Whether a fit estimates the sensor's mounting rotation in its fixture
// (mounting_rotation.h): MSPM only, where the known directions observe it.
enum class MountingRotation { kNone, kEstimate };
// "none" | "estimate".
std::string_view MountingRotationName(MountingRotation mounting);

// Why `method` does not estimate the mounting rotation (mounting_rotation.h,
// Observability); empty for MSPM, which does.
std::optional<std::string_view> MountingRotationRefusal(Method method);

// Dispatches to the solver of `method`; with MountingRotation::kEstimate, MSPM's
// SolveMountedKnownOrientationLsq, and for any other method an Estimate with
// Status kInvalidInput and MountingRotationRefusal's message. options.covariance
// reaches the norm fit and MSPM without a mounting rotation; the others give N^-1.
Estimate Calibrate(Method method, std::span<const StaticObservation> observations,
                   double K, const GaussHelmertOptions& options = {},
                   MountingRotation mounting = MountingRotation::kNone);

}  // namespace mpcal::estimators
