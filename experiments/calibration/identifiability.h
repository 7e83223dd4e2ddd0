// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Whether a calibration's intervals determine the parameters its method estimates:
// the bound of their design (estimators/bound/crlb.h) names a parameter that is not
// estimable, or whose a-priori standard deviation is beyond what any calibration
// could mean (SF 0.1, bias 0.1 K, angle 5 deg). Checked after the fit at the
// estimate, and before it on a rough design, where poses on one plane or cone would
// otherwise leave the fit diverging without a word of why.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "estimators/bound/crlb.h"
#include "estimators/model/observation.h"
#include "estimators/solvers/method.h"

namespace mpcal::experiments {

// The estimated parameters `bound` leaves undetermined, by name, in ParamIndex order.
std::vector<std::string> UndeterminedParameters(const estimators::Crlb& bound, double K);

// The same before a fit: the bound of the rough design of `observations` (their
// given directions, SPM and MSPM; for the norm methods the directions of the means
// from their centroid), at the nominal model with that centroid as its bias. On
// poses of one plane it names what the studies' check (studies/point_runner.cc)
// names at the nominal model. K and sigma [SI].
std::vector<std::string> UndeterminedBeforeFit(
    estimators::Method method,
    std::span<const estimators::StaticObservation> observations, double K, double sigma);

// "sf_z, b_z, theta_zy".
std::string ParameterList(const std::vector<std::string>& names);
// "the intervals do not determine <names> (...): add positions out of the plane or
// cone the intervals lie in".
std::string UndeterminedMessage(const std::vector<std::string>& names);

}  // namespace mpcal::experiments
