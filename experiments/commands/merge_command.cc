// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/merge_command.h"

#include <filesystem>
#include <iostream>
#include <optional>

#include "experiments/studies/study_shard.h"

namespace mpcal::experiments {

CLI::App* AddMergeCommand(CLI::App& app, MergeArgs& args) {
  CLI::App* merge = app.add_subcommand(
      "merge",
      "merge the shards of a study (each folder from `mpcal run STUDY --shard I/N --out "
      "DIR_I`, given in any order) into the files one `mpcal run STUDY` would write, "
      "byte for byte: summary.csv, trials.csv, report.md, ...; refuses shards that are "
      "missing, given twice, unfinished, damaged, or of another study or binary. The "
      "study file is loaded again from where the shards' runs named it");
  merge->add_option("DIR", args.shard_dirs, "the shards' folders")->required();
  merge->add_option("--out", args.out, "output folder")->required()->check(NonEmpty());
  AddProgressFlag(*merge, args.progress);
  return merge;
}

int MergeCommand(const MergeArgs& args) {
  std::optional<ProgressBar> bar;
  RunStudyOptions options;
  options.out_dir = args.out;
  options.command_line = args.command_line;
  options.on_progress = TrialsProgress(args.progress, bar);
  const std::vector<std::filesystem::path> dirs(args.shard_dirs.begin(),
                                                args.shard_dirs.end());
  const MergedStudy merged = MergeStudyShards(dirs, options);
  bar.reset();
  std::cout << "wrote " << (options.out_dir / "report.md").string() << " ("
            << merged.run.outcome.trials_done << " trials from " << dirs.size()
            << " shards)\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
