// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal fit-table STUDY --table CSV`: the per-sample noise and turntable rate that
// explain a published table of relative RMS errors (studies/fit_table.h).

#include <CLI/CLI.hpp>
#include <string>

#include "experiments/commands/cli.h"

namespace mpcal::experiments {

struct FitTableCommandArgs {
  StudyArgs study;
  std::string table_csv;
};

CLI::App* AddFitTableCommand(CLI::App& app, FitTableCommandArgs& args);
int FitTableCommand(const FitTableCommandArgs& args);

}  // namespace mpcal::experiments
