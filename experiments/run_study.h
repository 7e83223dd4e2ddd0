#pragma once
// `mpcal run` and `mpcal crlb`: a validated study configuration in, the output folder
// (summary.csv, crlb.csv, manifest.json, report.md, trials.csv) out.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/monte_carlo.h"
#include "experiments/study_config.h"

namespace mpcal::experiments {

struct RunStudyOptions {
  std::filesystem::path out_dir;
  int threads = 1;
  bool progress = false;
  std::int64_t block_size = 256;
  std::string command_line;  // recorded in the manifest
  const std::atomic<bool>* stop = nullptr;
};

struct RunStudyOutcome {
  std::int64_t trials_done = 0;
  bool interrupted = false;
  double wall_seconds = 0.0;
  std::int64_t failed_fits = 0;
  std::int64_t total_fits = 0;
};

// The generator and estimator of each sensor of the study.
std::vector<SensorSetup> MakeSensorSetups(const StudyConfig& config);

RunStudyOutcome RunStudy(const StudyConfig& config, const RunStudyOptions& options);

// Writes crlb.csv to out_dir and returns the table `mpcal crlb` prints.
std::string WriteCrlb(const StudyConfig& config, const std::filesystem::path& out_dir);

}  // namespace mpcal::experiments
