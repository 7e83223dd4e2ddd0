// SPDX-License-Identifier: BSD-3-Clause
// mpcal: Monte Carlo studies of the laboratory calibration of MEMS accelerometers
// and gyroscopes. This file only wires CLI11 to the subcommands (commands/); exit
// status: 0 ok, 1 runtime failure, 2 bad usage or input, 130 interrupted.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "experiments/commands/allan_command.h"
#include "experiments/commands/apply_command.h"
#include "experiments/commands/calibrate_command.h"
#include "experiments/commands/cli.h"
#include "experiments/commands/crlb_command.h"
#include "experiments/commands/design_command.h"
#include "experiments/commands/fit_table_command.h"
#include "experiments/commands/merge_command.h"
#include "experiments/commands/order_command.h"
#include "experiments/commands/plan_command.h"
#include "experiments/commands/run_command.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/commands/simulate_log_command.h"

namespace mpcal::experiments {
namespace {

constexpr char kDescription[] =
    "mpcal: Monte Carlo studies of MEMS accelerometer and gyroscope calibration by the\n"
    "six-position (SPM), modified six-position (MSPM), multi-position (MPM) and\n"
    "turntable multi-position (MMPM) methods, set against the Cramer-Rao bound.\n\n"
    "  mpcal crlb table1                   the bound only, in seconds (table1: a "
    "shipped\n"
    "      study, by name; mpcal --list-studies names them and says where they are)\n"
    "  mpcal run table1 --out t1           the Monte Carlo study\n"
    "  mpcal run table1.yaml --trials 500 --set gyroscope.turntable_rate_dps=60 --out t\n"
    "  mpcal run adis16354_population --out pop   a population\n"
    "      of sensors (Table 3): quantiles, yield, the navigation error "
    "(navigation.csv)\n"
    "  mpirun -n 4 mpcal-mpi run table1.yaml --threads 2 --out t   the same bytes on 4 "
    "ranks\n"
    "  mpcal run table1.yaml --shard 2/8 --out s2       one shard; then mpcal merge\n"
    "  mpcal fit-table table1 --table paper_table1   the noise that explains Table 1\n"
    "  mpcal design --positions 14 --criterion A --method mpm --max-tilt-deg 90\n"
    "  mpcal order drift                   the order of the positions that\n"
    "      lowers the bound under drift\n"
    "  mpcal plan table1 --target accelerometer.nonorthogonality<=0.01deg --out p\n"
    "      the shortest procedure whose bound meets the target, checked by Monte Carlo\n"
    "  mpcal simulate-log study.yaml --out log.csv      a synthetic recorded log\n"
    "  mpcal calibrate log.csv --sensor accelerometer --units counts --nominal-scale "
    "300 --out cal\n"
    "  mpcal apply cal/calibration.json log.csv --out fixed.csv\n\n"
    "Files go only where --out says (mpcal run needs it: summary.csv, manifest.json,\n"
    "report.md); without --out a command prints and writes nothing.\n"
    "Exit status: 0 ok, 1 runtime failure, 2 bad usage or study file, 130 interrupted.";

int Main(int argc, char** argv) {
  CLI::App app{kDescription, "mpcal"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(MPCAL_VERSION));
  app.add_flag_callback(
      "--list-studies",
      [] {
        std::cout << ListShipped(ShippedDir());
        throw CLI::Success();
      },
      "list the shipped studies and tables and the folders they are in; a name stands "
      "for its file wherever a command takes one");
  RunArgs run_args;
  CrlbArgs crlb_args;
  FitTableCommandArgs fit_args;
  AllanCommandArgs allan_args;
  DesignArgs design_args;
  CalibrateArgs calibrate_args;
  ApplyArgs apply_args;
  SimulateLogArgs simulate_args;
  MergeArgs merge_args;
  OrderArgs order_args;
  PlanArgs plan_args;
  CLI::App* run = AddRunCommand(app, run_args);
  CLI::App* crlb = AddCrlbCommand(app, crlb_args);
  CLI::App* fit = AddFitTableCommand(app, fit_args);
  CLI::App* allan = AddAllanCommand(app, allan_args);
  CLI::App* design = AddDesignCommand(app, design_args);
  CLI::App* order = AddOrderCommand(app, order_args);
  CLI::App* plan = AddPlanCommand(app, plan_args);
  CLI::App* calibrate = AddCalibrateCommand(app, calibrate_args);
  CLI::App* apply = AddApplyCommand(app, apply_args);
  CLI::App* simulate = AddSimulateLogCommand(app, simulate_args);
  CLI::App* merge = AddMergeCommand(app, merge_args);
  try {
    RequireKnownNames(app, argc, argv);
  } catch (const ConfigError& e) {
    std::cerr << "mpcal: error: " << e.what() << '\n';
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  const std::string command_line = CommandLine(argc, argv);
  for (std::string* line :
       {&run_args.command_line, &design_args.command_line, &calibrate_args.command_line,
        &apply_args.command_line, &simulate_args.command_line, &merge_args.command_line,
        &order_args.command_line, &plan_args.command_line}) {
    *line = command_line;
  }
  try {
    if (run->parsed()) return RunCommand(run_args);
    RequireOneProcess(app.get_subcommands().front()->get_name());
    if (crlb->parsed()) return CrlbCommand(crlb_args);
    if (fit->parsed()) return FitTableCommand(fit_args);
    if (allan->parsed()) return AllanCommand(allan_args);
    if (design->parsed()) return DesignCommand(design_args);
    if (order->parsed()) return OrderCommand(order_args);
    if (plan->parsed()) return PlanCommand(plan_args);
    if (calibrate->parsed()) return CalibrateCommand(calibrate_args);
    if (apply->parsed()) return ApplyCommand(apply_args);
    if (simulate->parsed()) return SimulateLogCommand(simulate_args);
    if (merge->parsed()) return MergeCommand(merge_args);
  } catch (...) {
    const Failure failure = DescribeFailure(std::current_exception(), command_line);
    std::cerr << "mpcal: error: " << failure.message << '\n';
    return failure.status;
  }
  return kExitUsage;
}

}  // namespace
}  // namespace mpcal::experiments

// The heap keeps what a command frees below 32 MB for its next allocation, instead of
// giving each block of 128 kB or more back to the system and taking it again as
// fresh, zeroed pages: a calibration reads a log into vectors of a few MB, and on a
// 52k-row log those page faults were 11 % of `calibrate --sensor imu`'s CPU time
// (177 -> 158 ms). What a command holds after a free is at most 32 MB more; its peak
// grew by 1-2 MB on a Table 1 run and a population run.
void KeepFreedMemoryForReuse() {
  constexpr int kBytes = 32 << 20;
  mallopt(M_MMAP_THRESHOLD, kBytes);
  mallopt(M_TRIM_THRESHOLD, kBytes);
}

int main(int argc, char** argv) {
  KeepFreedMemoryForReuse();
  return mpcal::experiments::Main(argc, argv);
}
