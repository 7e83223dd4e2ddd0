// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/run_study.h"

#include <stdexcept>
#include <string>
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

struct LeadingNamer {
  const StudyConfig& config;

  std::vector<std::string> operator()(const MonteCarloStudy&) const { return {}; }
  std::vector<std::string> operator()(const SampleSizeSweepStudy&) const {
    return SampleSizeSweepLeadingNames();
  }
  std::vector<std::string> operator()(const PositionSetsStudy&) const {
    return PositionSetsLeadingNames();
  }
  std::vector<std::string> operator()(const ParameterSweepStudy&) const {
    return ParameterSweepLeadingNames(config);
  }
};

}  // namespace

std::vector<std::string> StudyLeadingNames(const StudyConfig& config) {
  return std::visit(LeadingNamer{config}, config.variant);
}

std::vector<StudyPoint> StudyPoints(const StudyConfig& config) {
  return std::visit(PointMaker{config}, config.variant);
}

StudyRun RunStudy(const StudyConfig& config, const RunStudyOptions& given) {
  if (given.out_dir.empty()) return std::visit(Runner{config, given}, config.variant);
  std::vector<std::filesystem::path> inputs = StudyInputFiles(config, given.study_source);
  inputs.insert(inputs.end(), given.inputs.begin(), given.inputs.end());
  OutputFolder folder(given.out_dir, std::move(inputs));
  RunStudyOptions options = given;
  options.folder = &folder;
  StudyRun run = std::visit(Runner{config, options}, config.variant);
  folder.Commit();
  if (const RunStudyOutcome& o = run.outcome; !o.write_failure.empty()) {
    throw std::runtime_error(
        "the run stopped after " + std::to_string(o.trials_done) + " of " +
        std::to_string(o.trials_requested) + " trials: " + o.write_failure +
        "; the outputs in '" + given.out_dir.string() + "' cover the trials done. " +
        (o.resumable ? "Once there is space, continue with the same command and --resume"
                     : "No checkpoint was written yet: once there is space, run the "
                       "same command again"));
  }
  return run;
}

}  // namespace mpcal::experiments
