// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/fit_table_command.h"

#include <iostream>

#include "estimators/base/activity.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/fit_table.h"

namespace mpcal::experiments {

CLI::App* AddFitTableCommand(CLI::App& app, FitTableCommandArgs& args) {
  CLI::App* fit = app.add_subcommand(
      "fit-table",
      "find the per-sample noise and turntable rate that explain a published "
      "table of relative RMS errors, using the bound; with --out writes fit.json and "
      "fit_overrides.txt");
  AddStudyArgs(*fit, args.study);
  fit->add_option("--table", args.table_csv,
                  "CSV with columns sensor,parameter,axis,relative_rms_pct, or the name "
                  "of a shipped table (paper_table1; mpcal --list-studies)")
      ->required()
      ->transform(GivenOrShipped(ShippedKind::kTable));
  return fit;
}

int FitTableCommand(const FitTableCommandArgs& args) {
  const StudyConfig config = LoadStudyConfig(args.study.config, args.study.overrides);
  const Activity activity("fitting the noise model to the table '" + args.table_csv +
                          "'");
  if (args.study.out.empty()) {
    std::cout << RunFitTable(config, {args.table_csv, {}});
    return kExitOk;
  }
  std::vector<std::filesystem::path> inputs = StudyInputFiles(config, args.study.config);
  inputs.emplace_back(args.table_csv);
  OutputFolder folder(args.study.out, std::move(inputs));
  folder.Claim(std::vector<std::string>{"fit.json", "fit_overrides.txt"});
  std::cout << RunFitTable(config, {args.table_csv, folder.path()});
  folder.Commit();
  return kExitOk;
}

}  // namespace mpcal::experiments
