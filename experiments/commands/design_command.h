// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal design`: the N-direction set that optimises the A- or D-criterion of a
// method (estimators/design/design_search.h), optionally within a tilt limit or chosen
// from a list of reachable orientations; saved as a positions CSV that a study file's
// `positions:` reads, and scored against cube26 and the other named sets of N.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "estimators/base/config_error.h"
#include "estimators/design/design_search.h"
#include "experiments/commands/cli.h"

namespace mpcal::experiments {

// The methods a design is searched for: the norm method under either of its names
// (MPM, or MMPM on a turntable: the same information), or MSPM.
enum class DesignMethod { kMpm, kMmpm, kMspm };

struct DesignArgs {
  int count = 26;
  estimators::DesignCriterion criterion = estimators::DesignCriterion::kA;
  DesignMethod method = DesignMethod::kMpm;
  std::optional<double> max_tilt_deg;
  std::string reachable;  // a position set spec (name or PATH.csv); empty: the sphere
  int starts = 32;
  std::uint64_t seed = 1;
  std::filesystem::path out_csv;
  std::string command_line;  // recorded in the CSV's comment lines
};

// Searches, writes out_csv (nothing when it is empty: the design's CSV is then part of
// the text) and returns the printable comparison. Throws ConfigError for bad
// arguments.
std::string RunDesign(const DesignArgs& args);

CLI::App* AddDesignCommand(CLI::App& app, DesignArgs& args);
int DesignCommand(const DesignArgs& args);

}  // namespace mpcal::experiments
