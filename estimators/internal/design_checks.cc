// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/design_checks.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

void ValidateDirections(const std::vector<Eigen::Vector3d>& directions) {
  if (directions.empty()) {
    throw std::invalid_argument("Design.directions is empty: need at least one position");
  }
  for (std::size_t i = 0; i < directions.size(); ++i) {
    if (!IsUnitVector(directions[i])) {
      throw std::invalid_argument("Design.directions[" + std::to_string(i) +
                                  "] = " + VectorText(directions[i]) +
                                  " must be a finite unit vector (| |u| - 1 | <= " +
                                  NumberText(kUnitVectorTolerance) + ")");
    }
  }
}

void ValidatePositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("Design.") + field + " = " +
                                NumberText(value) + " must be finite and > 0");
  }
}

// samples_per_position >= 1 without per-position counts; else one count >= 1 per
// direction.
void ValidateSampleCounts(const Design& design) {
  const std::vector<int>& samples = design.samples;
  if (samples.empty()) {
    if (design.samples_per_position < 1) {
      throw std::invalid_argument(
          "Design.samples_per_position = " + std::to_string(design.samples_per_position) +
          " must be >= 1");
    }
    return;
  }
  if (samples.size() != design.directions.size()) {
    throw std::invalid_argument("Design.samples has " + std::to_string(samples.size()) +
                                " entries, expected one per direction (" +
                                std::to_string(design.directions.size()) + ")");
  }
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i] < 1) {
      throw std::invalid_argument("Design.samples[" + std::to_string(i) +
                                  "] = " + std::to_string(samples[i]) + " must be >= 1");
    }
  }
}

}  // namespace

void ValidateDesign(const Design& design) {
  ValidateDirections(design.directions);
  ValidatePositive("K", design.K);
  if (design.covariance) {
    const auto n = static_cast<Eigen::Index>(design.directions.size());
    if (design.covariance->positions() != n) {
      throw std::invalid_argument(
          "Design.covariance has " + std::to_string(design.covariance->positions()) +
          " positions, expected one per direction (" + std::to_string(n) + ")");
    }
    return;
  }
  ValidatePositive("sigma", design.sigma);
  ValidateSampleCounts(design);
}

double MeanVariance(const Design& design, std::size_t i) {
  const int n = design.samples.empty() ? design.samples_per_position : design.samples[i];
  return design.sigma * design.sigma / n;
}

}  // namespace mpcal::estimators
