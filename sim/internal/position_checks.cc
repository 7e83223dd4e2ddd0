// SPDX-License-Identifier: BSD-3-Clause
#include "sim/internal/position_checks.h"

#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::sim {

void ValidatePositionSet(const PositionSet& positions, std::string_view owner) {
  const auto reject = [&](const std::string& field, const std::string& value,
                          const char* constraint) {
    throw std::invalid_argument(std::string(owner) + "." + field + " = " + value + ": " +
                                constraint);
  };
  if (positions.directions.empty()) {
    reject("positions", "'" + positions.name + "' (empty)",
           "needs at least one position");
  }
  for (std::size_t i = 0; i < positions.directions.size(); ++i) {
    const Eigen::Vector3d& u = positions.directions[i];
    if (!estimators::IsUnitVector(u)) {
      reject("positions.directions[" + std::to_string(i) + "]",
             VectorText(u) + " (norm " + NumberText(u.norm()) + ")",
             "must be a finite unit vector");
    }
  }
}

}  // namespace mpcal::sim
