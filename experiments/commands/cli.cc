// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/cli.h"

#include <algorithm>
#include <csignal>
#include <new>

#include "estimators/base/activity.h"
#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/number_text.h"
#include "experiments/cluster/cluster.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/config/config_yaml.h"

namespace mpcal::experiments {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }

}  // namespace

CLI::Validator NonEmpty() {
  return CLI::Validator(
      [](const std::string& text) {
        return text.empty() ? std::string("must not be empty") : std::string();
      },
      "NONEMPTY");
}

CLI::Validator DecimalInRange(double min, double max) {
  const std::string range = "[" + NumberText(min) + ", " + NumberText(max) + "]";
  return CLI::Validator(
      [=](const std::string& text) {
        const DecimalNumber n = ParseDecimal(text);
        if (!n.value) return "'" + text + "' " + n.problem;
        if (!(*n.value >= min && *n.value <= max)) {
          return "'" + text + "' must be in " + range;
        }
        return std::string();
      },
      "in " + range);
}

CLI::Validator IntegerInRange(std::int64_t min, std::int64_t max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [=](std::string& text) {
        const DecimalNumber real = ParseDecimal(text);
        if (!real.value) {
          return "'" + text + "' " + real.problem + " (an integer in " + range + ")";
        }
        const DecimalInteger n = ParseDecimalInteger(text);
        if (!n.value || *n.value < min || *n.value > max) {
          return "'" + text + "' must be an integer in " + range;
        }
        text = std::to_string(*n.value);  // "1e3" as CLI11 converts it: "1000"
        return std::string();
      },
      "integer in " + range);
}

void AddSetOption(CLI::App& command, std::vector<std::string>& overrides) {
  command
      .add_option("--set", overrides,
                  "override a study key, e.g. --set gyroscope.noise.white_sigma_dps=0.5 "
                  "or --set positions=[[1,0,0],[0,1,0],[0,0,1]] (repeatable; keys: "
                  "experiments/configs/README.md)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void AddStudyArgs(CLI::App& command, StudyArgs& args) {
  command
      .add_option("CONFIG", args.config,
                  "study file (YAML), or the name of a shipped study (mpcal "
                  "--list-studies); keys: experiments/configs/README.md")
      ->required()
      ->transform(GivenOrShipped(ShippedKind::kStudy));
  command
      .add_option("--out", args.out,
                  "output folder; without it the command prints and writes nothing")
      ->check(NonEmpty());
  AddSetOption(command, args.overrides);
}

void AddProgressFlag(CLI::App& command, bool& progress) {
  progress = StderrIsTerminal();
  command.add_flag("--progress,!--no-progress", progress,
                   "force the progress bar on or off (default: on when stderr is a "
                   "terminal; under mpirun it is not: give --progress)");
}

std::function<void(std::int64_t, std::int64_t)> TrialsProgress(
    bool enabled, std::optional<ProgressBar>& bar) {
  if (!enabled) return {};
  return [&bar](std::int64_t done, std::int64_t total) {
    if (!bar) bar.emplace(true, total, "trials");
    bar->Update(done);
  };
}

std::string ShellQuote(std::string_view text) {
  constexpr std::string_view kSafe =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,+-@%";
  if (!text.empty() && text.find_first_not_of(kSafe) == std::string_view::npos) {
    return std::string(text);
  }
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::string CommandLine(int argc, char** argv) {
  std::string line = "mpcal";
  for (int i = 1; i < argc; ++i) line.append(" ").append(ShellQuote(argv[i]));
  return line;
}

namespace {

// " while <what the command was doing>" (activity.h), or "" when nothing was recorded.
std::string While(const std::string& activities) {
  return activities.empty() ? "" : " while " + activities;
}

}  // namespace

Failure DescribeFailure(std::exception_ptr error, std::string_view command_line) {
  try {
    std::rethrow_exception(error);
  } catch (const ConfigError& e) {
    TakeFailedActivities();  // the message names its file, key and value itself
    return {kExitUsage, e.what()};
  } catch (const RankFailure& e) {
    TakeFailedActivities();  // rank 0's activity is not the rank's
    return {e.exit_status, e.what()};
  } catch (const std::bad_alloc&) {
    return {kExitRuntime, "out of memory" + While(TakeFailedActivities()) +
                              ": the inputs are too large for this machine (`" +
                              std::string(command_line) + "`)"};
  } catch (const std::exception& e) {
    return {kExitRuntime, e.what() + While(TakeFailedActivities())};
  } catch (...) {
    return {kExitRuntime, "an unknown error" + While(TakeFailedActivities())};
  }
}

namespace {

// The long flags of `command` ("units", "no-progress", "help"), without their dashes.
std::vector<std::string> LongFlags(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back(name);
    for (const std::string& name : option->get_fnames()) names.push_back(name);
  }
  return names;
}

// "; did you mean 'x'?" for `name` among `names`, else `otherwise`: the one name it
// begins (a flag without its unit, "--max-tilt"), else the study file's suggestion.
std::string NearestName(const std::string& name, const std::vector<std::string>& names,
                        const std::string& otherwise) {
  const auto begun = [&](const std::string& n) { return n.starts_with(name); };
  if (std::count_if(names.begin(), names.end(), begun) == 1) {
    return "; did you mean '" + *std::find_if(names.begin(), names.end(), begun) + "'?";
  }
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string suggestion = config_yaml::SuggestName(name, views);
  return suggestion.starts_with("; did you mean") ? suggestion : otherwise;
}

}  // namespace

void RequireKnownNames(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || std::string_view(argv[1]).starts_with('-')) return;
  const std::string name = argv[1];
  std::vector<std::string> commands;
  const CLI::App* command = nullptr;
  for (const CLI::App* sub : app.get_subcommands({})) {
    commands.push_back(sub->get_name());
    if (sub->get_name() == name) command = sub;
  }
  if (!command) {
    throw ConfigError(
        "unknown command '" + name + "'" +
        config_yaml::SuggestName(
            name, std::vector<std::string_view>(commands.begin(), commands.end())));
  }
  const std::vector<std::string> flags = LongFlags(*command);
  for (int k = 2; k < argc; ++k) {
    const std::string_view word = argv[k];
    if (word == "--") return;  // what follows is no flag
    if (!word.starts_with("--")) continue;
    const std::string flag(word.substr(2, word.find('=') - 2));
    if (std::find(flags.begin(), flags.end(), flag) != flags.end()) continue;
    std::vector<std::string> dashed;
    for (const std::string& f : flags) dashed.push_back("--" + f);
    throw ConfigError("unknown flag '--" + flag + "' of mpcal " + name +
                      NearestName("--" + flag, dashed,
                                  "; `mpcal " + name + " --help` lists its flags"));
  }
}

void RequireOneProcess(std::string_view command) {
  const int ranks = LaunchedRanks();
  if (ranks <= 1) return;
  throw ConfigError("`mpcal " + std::string(command) + "` runs as one process, not as " +
                    std::to_string(ranks) +
                    " MPI ranks (each would do all the work into the same files); only "
                    "`mpcal run` shares a study among ranks");
}

void InstallStopHandlers() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

const std::atomic<bool>& StopFlag() { return g_stop; }

}  // namespace mpcal::experiments
