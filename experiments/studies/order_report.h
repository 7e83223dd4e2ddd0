// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What `mpcal order` writes and prints: the order searches of study_order.h as tables,
// the searched orders as positions CSVs, and the designs worth a Monte Carlo run.
//
// In out_dir (nothing is written without one):
//   orders.csv           the study's positions: the listed order, each random order
//                        (its draw) and the searched one (the passes and swaps that
//                        found it); per sensor its B_s [%] and the order's J
//   best_order_SET.csv   the study's positions in the searched order (`positions:`
//                        reads it), SET the set's name with ':' as '-'
//   equal_time.csv       (with equal-time sets) each set at the study's total time: n,
//                        its N and dwell, per sensor B_s listed and searched, the file
//                        of its searched order
//   order_SET_N.csv      each such set in its searched order
//   monte_carlo.txt      the designs to simulate, one a line, tab-separated: the
//                        `--set` values positions=... and samples_per_position=...,
//                        then what the design is: the study as listed, its searched
//                        order, and each sensor's least-bound set at equal time when
//                        that is another design
//   manifest.json        the command, the study as resolved, its inputs, the version
//                        and the search's options: nothing that changes between runs

#include <filesystem>
#include <string>
#include <vector>

#include "estimators/design/order_search.h"
#include "experiments/config/study_config.h"

namespace mpcal::experiments {

struct StudyOrderOptions {
  estimators::OrderSearchOptions search;
  std::vector<std::string> equal_time;  // position set specs; empty: none
  std::filesystem::path out_dir;        // empty: print only
  std::string command_line;             // recorded in manifest.json
  std::string study_source;             // the study file's path (manifest.json)
};

// Searches (study_order.h), writes the files above when out_dir is given and returns
// the printable summary. Throws ConfigError for a study or set that cannot be searched.
std::string RunStudyOrder(const StudyConfig& config, const StudyOrderOptions& options);

}  // namespace mpcal::experiments
