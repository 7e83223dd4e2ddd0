// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/crlb_command.h"

#include <iostream>

#include "estimators/base/activity.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/study_bound.h"

namespace mpcal::experiments {

CLI::App* AddCrlbCommand(CLI::App& app, CrlbArgs& args) {
  CLI::App* crlb =
      app.add_subcommand("crlb",
                         "print the Cramer-Rao bound at every design point of "
                         "the study (every N of a sample_size_sweep, set of "
                         "position_sets, value of a parameter_sweep: one "
                         "table, each row led by its point) and with --out "
                         "write crlb.csv, criteria.csv and positions.csv "
                         "(the design point's; directions.csv of every "
                         "point when they differ); no simulation");
  AddStudyArgs(*crlb, args.study);
  return crlb;
}

int CrlbCommand(const CrlbArgs& args) {
  const StudyConfig config = LoadStudyConfig(args.study.config, args.study.overrides);
  const Activity activity("computing the Cramer-Rao bound of study '" + config.name +
                          "' (positions: " + config.positions.name + ", " +
                          std::to_string(config.positions.directions.size()) +
                          " directions)");
  if (args.study.out.empty()) {
    std::cout << WriteStudyBound(config, {});
    return kExitOk;
  }
  OutputFolder folder(args.study.out, StudyInputFiles(config, args.study.config));
  folder.Claim(StudyBoundFiles(config));
  std::cout << WriteStudyBound(config, folder.path());
  folder.Commit();
  return kExitOk;
}

}  // namespace mpcal::experiments
