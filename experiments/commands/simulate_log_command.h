// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal simulate-log STUDY --out log.txt`: one trial of a study as the text a logger
// records (sim/log_generator.h: static dwells, smooth or handheld reorientations with
// the matching gyro signal, an initial static stretch, turntable dwells for a
// gyroscope calibrated by MMPM), in units or raw ADC counts (the study's `log`
// section), and its truth beside it (TruthPath): what happened when and the true
// parameters.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/commands/cli.h"
#include "experiments/config/study_config.h"

namespace mpcal::experiments {

struct SimulateLogArgs {
  StudyArgs study;  // study.out: the log file
  std::uint64_t seed = 0;
  bool seed_given = false;
  // Where to write the rests as imucal's section list (a six-face study), if asked.
  std::string sections;
  std::string command_line;
};

CLI::App* AddSimulateLogCommand(CLI::App& app, SimulateLogArgs& args);
int SimulateLogCommand(const SimulateLogArgs& args);

// Where the truth of the log at `log` goes: beside it, named after it (imu.csv ->
// imu.truth.json), so that two logs in one folder keep their own.
std::filesystem::path TruthPath(const std::filesystem::path& log);

// The log's text and its truth's, for a study and seed (the command writes them).
struct SimulatedLogFiles {
  std::string log;
  std::string truth_json;
};
// `source` names the study file in truth.json and in messages. Throws ConfigError,
// before a sample is drawn, when the log would have more lines than calibrate reads
// (kMaxLogLines, experiments/logs/recorded_log.h), and for what sim::GenerateLog
// refuses.
SimulatedLogFiles SimulateLog(const StudyConfig& config, const std::string& source,
                              std::uint64_t seed, const std::string& made_by);
// The rests of the study's log as imucal's section list (logs/imucal_sections.h):
// one section per pose, its whole rest (the initial stretch with the first dwell),
// named by the pose's direction (x_p for +x up, ...). Throws ConfigError naming
// `source` unless the positions are the six faces +-x, +-y, +-z, each once, and the
// dwells static (no turntable).
std::string RestSectionsJson(const StudyConfig& config, const std::string& source,
                             std::uint64_t seed);
// The same log's text handed to `write` a piece at a time (memory independent of the
// log's length); returns the truth's. Throws as SimulateLog does, before `write` is
// first called.
std::string WriteSimulatedLog(const StudyConfig& config, const std::string& source,
                              std::uint64_t seed, const std::string& made_by,
                              const std::function<void(std::string_view)>& write);

}  // namespace mpcal::experiments
