// SPDX-License-Identifier: BSD-3-Clause
// A noise-free MPM calibration through the installed package: the readings of an
// accelerometer with the errors of [Paper, Table 1] on sim's cube26 positions, fitted
// by the Gauss-Helmert norm solver, must give the true parameters back. Exit 0 when
// they do, 1 (naming the parameter) when not.
#include <cmath>
#include <iostream>
#include <vector>

#include "estimators/base/units.h"
#include "estimators/model/calibration_model.h"
#include "estimators/model/observation.h"
#include "estimators/solvers/gauss_helmert.h"
#include "sim/position_set.h"

int main() {
  namespace est = mpcal::estimators;
  const double g = mpcal::kStandardGravityMps2;
  const est::CalibrationModel truth = est::CalibrationModel::FromParts(
      Eigen::Vector3d::Constant(5e-4),
      Eigen::Vector3d::Constant(mpcal::MilliGToMps2(2.0)),
      Eigen::Vector3d::Constant(mpcal::DegToRad(0.05)));
  std::vector<est::StaticObservation> observations;
  for (const Eigen::Vector3d& u : mpcal::sim::MakePositionSet("cube26").directions) {
    observations.push_back(
        {.mean = truth.Forward(g * u), .sample_count = 4100, .sigma = 0.046});
  }
  const est::Estimate estimate = est::SolveGaussHelmertNorm(observations, g);
  if (!estimate.ok()) {
    std::cerr << "consumer: the fit failed: " << estimate.message << '\n';
    return 1;
  }
  // Exact readings: the answer is the truth up to rounding of readings ~g amplified
  // by the normal matrix's scaled condition (~1e2), well inside 1e-12 of each
  // parameter's scale (1 for SF and th, g for the biases; the unit tests' bound).
  for (int j = 0; j < est::kNumParams; ++j) {
    const double scale = (j >= est::kBiasX && j <= est::kBiasZ) ? g : 1.0;
    if (!(std::abs(estimate.xi[j] - truth.xi()[j]) <= 1e-12 * scale)) {
      std::cerr << "consumer: parameter " << est::ParamName(j) << " is " << estimate.xi[j]
                << ", not " << truth.xi()[j] << '\n';
      return 1;
    }
  }
  std::cout << "consumer: cube26 recovered the 9 parameters in " << estimate.iterations
            << " iterations\n";
  return 0;
}
