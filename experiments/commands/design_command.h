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
#include <string_view>

#include "estimators/base/config_error.h"
#include "estimators/design/design_search.h"
#include "experiments/commands/cli.h"

namespace mpcal::experiments {

// The methods a design is searched for: the norm method under either of its names
// (MPM, or MMPM on a turntable: the same information), or MSPM.
enum class DesignMethod { kMpm, kMmpm, kMspm };
// "mpm", "mmpm", "mspm"; the criteria "A", "D".
std::string_view DesignMethodName(DesignMethod method);
std::string_view CriterionName(estimators::DesignCriterion criterion);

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

// The ranges of the flags (CLI11 checks them on the command line, SearchDesign for a
// caller in code).
inline constexpr int kMaxDesignPositions = 100000;
inline constexpr int kMaxDesignStarts = 100000;
inline constexpr double kMinTiltDeg = 1.0, kMaxTiltDeg = 180.0;

// The search of `args` (out_csv is not read): the best design found. Throws
// ConfigError for arguments out of their ranges, and when no identifiable design
// was found.
estimators::DesignSearchResult SearchDesign(const DesignArgs& args);

// The positions CSV of a design (the format `positions:` reads), with the comment
// lines of how it was made.
std::string DesignCsv(const DesignArgs& args, const estimators::DesignSearchResult& best);

// Searches, writes out_csv (nothing when it is empty: the design's CSV is then part of
// the text) and returns the printable comparison. Throws ConfigError for bad
// arguments.
std::string RunDesign(const DesignArgs& args);

CLI::App* AddDesignCommand(CLI::App& app, DesignArgs& args);
int DesignCommand(const DesignArgs& args);

}  // namespace mpcal::experiments
