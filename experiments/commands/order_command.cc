// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/order_command.h"

#include <iostream>

#include "estimators/base/activity.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/order_report.h"

namespace mpcal::experiments {

CLI::App* AddOrderCommand(CLI::App& app, OrderArgs& args) {
  CLI::App* order = app.add_subcommand(
      "order",
      "search the order of a monte_carlo study's positions that lowers its bound under "
      "drift (the full-noise bound; pairwise swaps from the listed order, against "
      "random orders), and with --equal-time other sets at the study's total time, "
      "each in its searched order; no simulation. Prints the orders; with --out "
      "writes orders.csv, the orders as positions CSVs, equal_time.csv and "
      "monte_carlo.txt (the designs worth a run)");
  AddStudyArgs(*order, args.study);
  order
      ->add_option("--random-orders", args.random_orders,
                   "random orders evaluated for comparison (default 30)")
      ->transform(IntegerInRange(0, 100000));
  order->add_option("--seed", args.seed, "seed of the random orders (default 1)")
      ->transform(IntegerInRange(0, kMaxSeed));
  order->add_option("--passes", args.passes, "most passes of swaps (default 3)")
      ->transform(IntegerInRange(1, 1000));
  order
      ->add_option("--equal-time", args.equal_time,
                   "position sets (names or CSV files) to compare at the study's total "
                   "time: n positions dwell T/n - transition_s each")
      ->delimiter(',');
  return order;
}

int OrderCommand(const OrderArgs& args) {
  const StudyConfig config = LoadStudyConfig(args.study.config, args.study.overrides);
  const Activity activity("searching the order of the positions of study '" +
                          config.name + "' (positions: " + config.positions.name + ")");
  StudyOrderOptions options;
  options.search.random_orders = args.random_orders;
  options.search.seed = args.seed;
  options.search.max_passes = args.passes;
  options.equal_time = args.equal_time;
  options.out_dir = args.study.out;
  options.command_line = args.command_line;
  options.study_source = args.study.config;
  std::cout << RunStudyOrder(config, options);
  return kExitOk;
}

}  // namespace mpcal::experiments
