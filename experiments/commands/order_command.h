// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal order STUDY`: the order of a study's positions that lowers its bound under
// drift, and the number of positions and their dwell at the study's total time
// (studies/study_order.h, studies/order_report.h); no simulation.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/commands/cli.h"

namespace mpcal::experiments {

struct OrderArgs {
  StudyArgs study;
  int random_orders = 30;
  std::uint64_t seed = 1;
  int passes = 3;
  std::vector<std::string> equal_time;
  std::string command_line;  // recorded in manifest.json
};

CLI::App* AddOrderCommand(CLI::App& app, OrderArgs& args);
// Prints the orders evaluated (and writes them with --out); returns the exit status.
// Throws ConfigError for a bad study file or set.
int OrderCommand(const OrderArgs& args);

}  // namespace mpcal::experiments
