// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/population.h"

#include <array>

#include "sim/normal.h"

namespace mpcal::experiments {

estimators::ParamVector DrawTruth(const estimators::ParamVector& mean,
                                  const estimators::ParamVector& sd,
                                  sim::SensorKind sensor, std::uint64_t seed,
                                  std::uint64_t trial) {
  std::array<double, estimators::kNumParams + 1> z{};  // variates come in pairs
  sim::PreciseNormals(
      sim::MakeRandomKey(seed, trial),
      {0, static_cast<std::uint32_t>(sensor), sim::StreamTag::kPopulationTruth}, 0, z);
  estimators::ParamVector xi = mean;
  for (int j = 0; j < estimators::kNumParams; ++j) {
    xi[j] += sd[j] * z[static_cast<std::size_t>(j)];
  }
  return xi;
}

}  // namespace mpcal::experiments
