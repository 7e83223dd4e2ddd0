// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/run_study.h"

#include <variant>

#include "experiments/studies/monte_carlo_study.h"
#include "experiments/studies/parameter_sweep.h"
#include "experiments/studies/position_sets.h"
#include "experiments/studies/sample_size_sweep.h"

namespace mpcal::experiments {
namespace {

struct Runner {
  const StudyConfig& config;
  const RunStudyOptions& options;

  StudyRun operator()(const MonteCarloStudy&) const {
    return RunMonteCarloStudy(config, options);
  }
  StudyRun operator()(const SampleSizeSweepStudy&) const {
    return RunSampleSizeSweep(config, options);
  }
  StudyRun operator()(const PositionSetsStudy&) const {
    return RunPositionSets(config, options);
  }
  StudyRun operator()(const ParameterSweepStudy&) const {
    return RunParameterSweep(config, options);
  }
};

struct PointMaker {
  const StudyConfig& config;

  std::vector<StudyPoint> operator()(const MonteCarloStudy&) const {
    return MonteCarloStudyPoints(config);
  }
  std::vector<StudyPoint> operator()(const SampleSizeSweepStudy&) const {
    return SampleSizeSweepStudyPoints(config);
  }
  std::vector<StudyPoint> operator()(const PositionSetsStudy&) const {
    return PositionSetsStudyPoints(config);
  }
  std::vector<StudyPoint> operator()(const ParameterSweepStudy&) const {
    return ParameterSweepStudyPoints(config);
  }
};

}  // namespace

std::vector<StudyPoint> StudyPoints(const StudyConfig& config) {
  return std::visit(PointMaker{config}, config.variant);
}

StudyRun RunStudy(const StudyConfig& config, const RunStudyOptions& given) {
  std::vector<std::filesystem::path> inputs = StudyInputFiles(config, given.study_source);
  inputs.insert(inputs.end(), given.inputs.begin(), given.inputs.end());
  OutputFolder folder(given.out_dir, std::move(inputs));
  RunStudyOptions options = given;
  options.folder = &folder;
  StudyRun run = std::visit(Runner{config, options}, config.variant);
  folder.Commit();
  return run;
}

}  // namespace mpcal::experiments
