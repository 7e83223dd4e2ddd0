// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/sweep_points.h"

#include "experiments/config/key_error.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_patch.h"
#include "experiments/config/study_yaml.h"

namespace mpcal::experiments {

std::vector<SweepPoint> ParameterSweepPoints(const StudyConfig& study) {
  const auto* sweep = std::get_if<ParameterSweepStudy>(&study.variant);
  if (sweep == nullptr) return {};
  StudyConfig base = study;
  base.variant = MonteCarloStudy{};
  std::vector<std::optional<estimators::Method>> methods(sweep->methods.begin(),
                                                         sweep->methods.end());
  if (methods.empty()) methods.emplace_back();  // each sensor's own method
  std::vector<SweepPoint> points;
  for (std::size_t v = 0; v < sweep->values.size(); ++v) {
    const std::string& value = sweep->values[v];
    for (const std::optional<estimators::Method>& method : methods) {
      try {
        StudyPatch patch;
        for (const std::string& key : sweep->keys) {
          patch.push_back(
              {.key = key, .value = ReadValueText(key, value, StudyKind::kMonteCarlo)});
        }
        for (const SensorStudyConfig& s : study.sensors) {
          if (!method) continue;
          patch.push_back({.key = std::string(SensorName(s.kind)) + ".method",
                           .value = std::string(MethodLabel(s.kind, *method))});
        }
        SweepPoint point{value, method, Patched(base, patch)};
        point.config.seed = PointSeed(study.seed, v);
        points.push_back(std::move(point));
      } catch (const KeyError& e) {
        const std::string with =
            method ? " with method " + std::string(estimators::MethodName(*method)) : "";
        throw KeyError("sweep.values[" + std::to_string(v) + "]", KeyError::Place::kValue,
                       "gives a point" + with + " that is not a valid study: " + e.what(),
                       value);
      }
    }
  }
  return points;
}

std::string SweepColumn(const ParameterSweepStudy& sweep) {
  const auto last = [](const std::string& key) {
    return key.substr(key.find_last_of('.') + 1);
  };
  if (sweep.keys.empty()) return "value";
  for (const std::string& key : sweep.keys) {
    if (last(key) != last(sweep.keys.front())) return "value";
  }
  return last(sweep.keys.front());
}

}  // namespace mpcal::experiments
