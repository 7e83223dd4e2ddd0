// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal crlb STUDY`: the Cramér–Rao bound and design scores of a study's design
// point, without simulation; with --out writes crlb.csv, criteria.csv, positions.csv.

#include <CLI/CLI.hpp>

#include "estimators/base/config_error.h"
#include "experiments/commands/cli.h"

namespace mpcal::experiments {

struct CrlbArgs {
  StudyArgs study;
};

CLI::App* AddCrlbCommand(CLI::App& app, CrlbArgs& args);
// Prints the table; returns the exit status. Throws ConfigError for a bad study file.
int CrlbCommand(const CrlbArgs& args);

}  // namespace mpcal::experiments
