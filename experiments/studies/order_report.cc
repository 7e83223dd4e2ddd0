// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/order_report.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimators/base/atomic_files.h"
#include "estimators/base/number_format.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/build_info.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/study_order.h"
#include "sim/position_set.h"

namespace mpcal::experiments {
namespace {

namespace fs = std::filesystem;

// A set's name as part of a file name: a CSV path's stem, ':' as '-'.
std::string FileStem(const std::string& spec) {
  std::string stem = spec;
  if (stem.size() > 4 && stem.ends_with(".csv")) stem = fs::path(stem).stem().string();
  std::replace(stem.begin(), stem.end(), ':', '-');
  return stem;
}

std::vector<std::string> SensorNames(const StudyConfig& config) {
  std::vector<std::string> names;
  for (const SensorStudyConfig& s : config.sensors)
    names.emplace_back(SensorName(s.kind));
  return names;
}

std::string Text(double value) { return FormatNumber(value); }

// One row per sensor of one order; `search` the passes and swaps that found it ("," for
// the orders no search found).
void OrderRows(std::ostringstream& csv, const SetOrder& set, const char* order,
               const std::string& draw, const std::string& search, double objective,
               const std::vector<double>& bounds,
               const std::vector<std::string>& sensors) {
  for (std::size_t s = 0; s < sensors.size(); ++s) {
    csv << set.positions << ',' << set.samples_per_position << ',' << order << ',' << draw
        << ',' << search << ',' << Text(objective) << ',' << sensors[s] << ','
        << Text(bounds[s]) << '\n';
  }
}

std::string OrdersCsv(const SetOrder& set, const std::vector<std::string>& sensors) {
  static constexpr std::array<std::string_view, 9> kColumns = {
      "positions",
      "samples_per_position",
      "order",
      "draw",
      "passes",
      "swaps",
      "objective",
      "sensor",
      "mean_relative_crlb_full_noise_pct"};
  std::ostringstream csv;
  WriteCsvHeader(csv, kColumns);
  OrderRows(csv, set, "listed", "", ",", set.search.listed.value, set.listed_bounds,
            sensors);
  for (std::size_t k = 0; k < set.search.random.size(); ++k) {
    OrderRows(csv, set, "random", std::to_string(k), ",", set.search.random[k].value,
              set.random_bounds[k], sensors);
  }
  OrderRows(csv, set, "searched", "",
            std::to_string(set.search.passes) + "," + std::to_string(set.search.swaps),
            set.search.searched.value, set.searched_bounds, sensors);
  return csv.str();
}

// The file of an equal-time set's searched order, relative to out_dir.
std::string EqualTimeFile(const SetOrder& set) {
  return "order_" + FileStem(set.positions) + "_" +
         std::to_string(set.samples_per_position) + ".csv";
}

std::string EqualTimeCsv(const std::vector<SetOrder>& sets, const StudyConfig& config,
                         double total_s, const std::vector<std::string>& sensors) {
  static constexpr std::array<std::string_view, 9> kColumns = {
      "positions",
      "count",
      "samples_per_position",
      "dwell_s",
      "total_s",
      "sensor",
      "listed_mean_relative_crlb_full_noise_pct",
      "searched_mean_relative_crlb_full_noise_pct",
      "searched_order_csv"};
  std::ostringstream csv;
  WriteCsvHeader(csv, kColumns);
  for (const SetOrder& set : sets) {
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      csv << set.positions << ',' << set.count << ',' << set.samples_per_position << ','
          << Text(set.samples_per_position / config.sample_rate_hz) << ','
          << Text(total_s) << ',' << sensors[s] << ',' << Text(set.listed_bounds[s])
          << ',' << Text(set.searched_bounds[s]) << ',' << EqualTimeFile(set) << '\n';
    }
  }
  return csv.str();
}

struct MonteCarloDesign {
  std::string positions;  // the value of positions=
  int samples = 0;
  std::vector<Eigen::Vector3d> directions;  // to tell designs apart
  std::string label;
};

// The study as listed, its searched order, and each sensor's least-bound set at
// equal time (the first least, in the order given) unless it is one of those.
std::vector<MonteCarloDesign> MonteCarloDesigns(const StudyConfig& config,
                                                const SetOrder& study,
                                                const std::vector<SetOrder>& sets,
                                                const fs::path& out_dir,
                                                const std::vector<std::string>& sensors) {
  const std::string name = config.positions.name;
  std::vector<MonteCarloDesign> designs = {
      {name, study.samples_per_position, config.positions.directions,
       "reference: " + name + " as listed"},
      {(out_dir / ("best_order_" + FileStem(name) + ".csv")).string(),
       study.samples_per_position, study.searched_directions, name + ", searched order"}};
  for (std::size_t s = 0; s < sensors.size() && !sets.empty(); ++s) {
    const SetOrder* least = &sets.front();
    for (const SetOrder& set : sets) {
      if (set.searched_bounds[s] < least->searched_bounds[s]) least = &set;
    }
    const auto same =
        std::find_if(designs.begin() + 1, designs.end(), [&](const auto& d) {
          return d.samples == least->samples_per_position &&
                 d.directions == least->searched_directions;
        });
    if (same != designs.end()) {
      same->label += "; least " + sensors[s] + " bound";
    } else {
      designs.push_back(
          {(out_dir / EqualTimeFile(*least)).string(), least->samples_per_position,
           least->searched_directions,
           "least " + sensors[s] + " bound: " + least->positions + ", searched order"});
    }
  }
  return designs;
}

std::string MonteCarloText(const std::vector<MonteCarloDesign>& designs) {
  std::string text;
  for (const MonteCarloDesign& d : designs) {
    text += "positions=" + d.positions +
            "\tsamples_per_position=" + std::to_string(d.samples) + "\t" + d.label + "\n";
  }
  return text;
}

nlohmann::json Manifest(const StudyConfig& config, const StudyOrderOptions& options) {
  const estimators::OrderSearchOptions& o = options.search;
  return {{"mpcal_version", Version()},
          {"command", options.command_line},
          {"config_source", options.study_source},
          {"config_resolved", WriteStudyYaml(config)},
          {"inputs", StudyInputs(config)},
          {"name", config.name},
          {"random_orders", o.random_orders},
          {"seed", o.seed},
          {"max_passes", o.max_passes},
          {"tolerance", o.tolerance},
          {"equal_time", options.equal_time}};
}

// The files WriteFiles writes besides manifest.json.
std::vector<std::string> OutputNames(const StudyConfig& config,
                                     const StudyOrderOptions& options,
                                     const std::vector<SetOrder>& sets) {
  std::vector<std::string> names = {
      "orders.csv", "best_order_" + FileStem(config.positions.name) + ".csv",
      "monte_carlo.txt"};
  if (!options.equal_time.empty()) names.emplace_back("equal_time.csv");
  for (const SetOrder& set : sets) names.push_back(EqualTimeFile(set));
  return names;
}

void WriteFiles(const StudyConfig& config, const StudyOrderOptions& options,
                const SetOrder& study, const std::vector<SetOrder>& sets) {
  const fs::path& dir = options.out_dir;
  const std::vector<std::string> sensors = SensorNames(config);
  std::vector<fs::path> inputs = StudyInputFiles(config, options.study_source);
  for (const std::string& spec : options.equal_time) inputs.emplace_back(spec);
  OutputFolder folder(dir, std::move(inputs));
  folder.Claim(OutputNames(config, options, sets));
  WriteFileAtomically(dir / "orders.csv", OrdersCsv(study, sensors));
  const std::string name = config.positions.name;
  WriteFileAtomically(
      dir / ("best_order_" + FileStem(name) + ".csv"),
      sim::PositionSetCsv(study.searched_directions,
                          name +
                              " in the order of the least bound under "
                              "drift (mpcal order, " +
                              std::to_string(study.search.passes) + " passes of swaps)"));
  if (!options.equal_time.empty()) {
    WriteFileAtomically(dir / "equal_time.csv",
                        EqualTimeCsv(sets, config, StudyTotalTime(config), sensors));
  }
  for (const SetOrder& set : sets) {
    WriteFileAtomically(
        dir / EqualTimeFile(set),
        sim::PositionSetCsv(set.searched_directions,
                            set.positions + " at " +
                                std::to_string(set.samples_per_position) +
                                " samples a position, in the order of the "
                                "least bound under drift (mpcal order)"));
  }
  WriteFileAtomically(dir / "monte_carlo.txt", MonteCarloText(MonteCarloDesigns(
                                                   config, study, sets, dir, sensors)));
  WriteFileAtomically(dir / "manifest.json", Manifest(config, options).dump(2) + "\n");
  folder.Commit();
}

std::string Line(const std::string& what, const std::string& j,
                 const std::vector<double>& bounds) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, "  %-36s %-10s", what.c_str(), j.c_str());
  std::string line = buffer;
  for (const double b : bounds) {
    std::snprintf(buffer, sizeof buffer, " %-15.4g", b);
    line += buffer;
  }
  return line + "\n";
}

std::string Summary(const StudyConfig& config, const SetOrder& study,
                    const std::vector<SetOrder>& sets, std::int64_t evaluations) {
  std::ostringstream text;
  const std::vector<std::string> sensors = SensorNames(config);
  text << "order of the " << study.count << " positions of " << study.positions << " ("
       << study.samples_per_position
       << " samples a position) under the study's whole noise model\n"
          "J: the mean over the sensors of the mean relative full-noise bound over the "
          "nine parameters, over that of the listed order (below 1 is better)\n\n";
  std::string head = "  order                                J         ";
  for (const std::string& s : sensors) head += " " + s + ", %";
  text << head << "\n" << Line("as listed", "1", study.listed_bounds);
  for (std::size_t k = 0; k < study.search.random.size(); ++k) {
    text << Line("random " + std::to_string(k), Text(study.search.random[k].value),
                 study.random_bounds[k]);
  }
  text << Line("searched (" + std::to_string(study.search.passes) + " passes, " +
                   std::to_string(study.search.swaps) + " swaps)",
               Text(study.search.searched.value), study.searched_bounds);
  if (!sets.empty()) {
    text << "\nat the study's total time of " << StudyTotalTime(config)
         << " s, each set as listed / searched (mean relative full-noise bound, %):\n";
    for (const SetOrder& set : sets) {
      text << "  " << set.positions << " (" << set.count << " positions, "
           << set.samples_per_position << " samples):";
      for (std::size_t s = 0; s < sensors.size(); ++s) {
        text << " " << sensors[s] << " " << Text(set.listed_bounds[s]) << " / "
             << Text(set.searched_bounds[s]);
      }
      text << "\n";
    }
  }
  text << "\n" << evaluations << " orders evaluated\n";
  return text.str();
}

}  // namespace

std::string RunStudyOrder(const StudyConfig& config, const StudyOrderOptions& options) {
  const SetOrder study = SearchStudyOrder(config, options.search);
  const std::vector<SetOrder> sets =
      SearchEqualTimeOrders(config, options.equal_time, options.search);
  std::int64_t evaluations = study.search.evaluations;
  for (const SetOrder& set : sets) evaluations += set.search.evaluations;
  std::string text = Summary(config, study, sets, evaluations);
  if (!options.out_dir.empty()) {
    WriteFiles(config, options, study, sets);
    text += "wrote " + (options.out_dir / "orders.csv").string() + " and the orders\n";
  } else {
    text += "(no --out: nothing written)\n";
  }
  return text;
}

}  // namespace mpcal::experiments
