// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/config/study_config.h"

#include <algorithm>
#include <cmath>

#include "experiments/config/parameter_labels.h"
#include "experiments/config/sweep_points.h"
#include "sim/noise_process.h"

namespace mpcal::experiments {
namespace {

constexpr std::string_view kStudyKindNames[] = {"monte_carlo", "sample_size_sweep",
                                                "position_sets", "parameter_sweep"};

// Fig. 2b's sizes: the default of trials_at_samples_per_position, where in the grid.
constexpr int kDefaultTrialsAt[] = {500, 7000};

void AddInput(const std::string& name, const std::string& sha256,
              std::vector<std::pair<std::string, std::string>>& inputs) {
  if (sha256.empty()) return;
  for (const auto& input : inputs) {
    if (input.first == name) return;
  }
  inputs.emplace_back(name, sha256);
}

void AddInput(const sim::PositionSet& set,
              std::vector<std::pair<std::string, std::string>>& inputs) {
  AddInput(set.name, set.sha256, inputs);
}

}  // namespace

sim::NoiseModel PerSampleNoise(const SensorStudyConfig& sensor, double sample_rate_hz) {
  sim::NoiseModel noise = sensor.noise;
  noise.white_sigma = sim::WhiteSigmaPerSample(sensor.noise, sample_rate_hz);
  noise.white_density_per_sqrt_hz = 0.0;
  return noise;
}

std::string_view MethodLabelOf(const SensorStudyConfig& sensor) {
  if (sensor.integration) return "integration";
  if (sensor.known_angle) return "known_angle";
  return MethodLabel(sensor.kind, sensor.method);
}

std::string_view StudyKindName(StudyKind kind) {
  return kStudyKindNames[static_cast<std::size_t>(kind)];
}

std::optional<StudyKind> ParseStudyKind(std::string_view name) {
  for (std::size_t k = 0; k < std::size(kStudyKindNames); ++k) {
    if (kStudyKindNames[k] == name) return static_cast<StudyKind>(k);
  }
  return std::nullopt;
}

std::vector<int> TrialsAtSamplesPerPosition(const SampleSizeSweepStudy& sweep) {
  if (sweep.trials_at_samples_per_position) return *sweep.trials_at_samples_per_position;
  std::vector<int> at;
  for (const int n : kDefaultTrialsAt) {
    if (std::find(sweep.samples_per_position.begin(), sweep.samples_per_position.end(),
                  n) != sweep.samples_per_position.end()) {
      at.push_back(n);
    }
  }
  return at;
}

int SharedSamples(std::int64_t total_samples, const sim::PositionSet& set) {
  const auto n = static_cast<double>(set.directions.size());
  return static_cast<int>(
      std::max<long long>(1, std::llround(static_cast<double>(total_samples) / n)));
}

const SensorStudyConfig* FindSensor(const StudyConfig& study, sim::SensorKind kind) {
  for (const SensorStudyConfig& s : study.sensors) {
    if (s.kind == kind) return &s;
  }
  return nullptr;
}

std::vector<std::pair<std::string, std::string>> StudyInputs(const StudyConfig& study) {
  std::vector<std::pair<std::string, std::string>> inputs;
  AddInput(study.positions, inputs);
  if (const auto* sets = std::get_if<PositionSetsStudy>(&study.variant)) {
    for (const sim::PositionSet& set : sets->sets) AddInput(set, inputs);
  }
  if (study.kind() == StudyKind::kParameterSweep) {
    for (const SweepPoint& point : ParameterSweepPoints(study)) {
      AddInput(point.config.positions, inputs);
    }
  }
  if (study.log.motion) {
    AddInput(study.log.motion->motion->name, study.log.motion->motion->sha256, inputs);
  }
  return inputs;
}

std::vector<std::filesystem::path> StudyInputFiles(
    const StudyConfig& study, const std::filesystem::path& study_file) {
  std::vector<std::filesystem::path> files;
  if (!study_file.empty()) files.push_back(study_file);
  for (const auto& [path, digest] : StudyInputs(study)) files.emplace_back(path);
  return files;
}

std::uint64_t PointSeed(std::uint64_t seed, std::size_t point) {
  return (seed + static_cast<std::uint64_t>(point) * 0x9E3779B9u) & 0xFFFFFFFFu;
}

}  // namespace mpcal::experiments
