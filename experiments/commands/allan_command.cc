// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/allan_command.h"

#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_yaml.h"
#include "experiments/logs/allan.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/output/output_folder.h"
#include "experiments/output/summary.h"
#include "sim/noise_process.h"

namespace mpcal::experiments {
namespace {

struct Series {
  std::string axis;
  std::vector<double> y;
};

struct Source {
  std::vector<Series> axes;
  double sample_rate_hz = 0.0;
  std::string unit;
};

const SensorStudyConfig& SensorOf(const StudyConfig& config, sim::SensorKind kind) {
  if (const SensorStudyConfig* s = FindSensor(config, kind)) return *s;
  throw ConfigError("--sensor " + std::string(SensorName(kind)) +
                    ": the study file has no such sensor section");
}

// Three axes of raw-mode noise from the sensor's model, in display units.
Source Generate(const StudyConfig& config, const AllanArgs& args) {
  const SensorStudyConfig& sensor = SensorOf(config, args.sensor);
  const ParameterLabel bias = LabelOf(sensor.kind, estimators::kBiasX);
  Source source{{}, config.sample_rate_hz, std::string(bias.unit)};
  for (int axis = 0; axis < 3; ++axis) {
    Series s{std::string(1, "xyz"[axis]),
             std::vector<double>(static_cast<std::size_t>(args.samples))};
    sim::NoiseSeriesOptions o{sensor.kind, PerSampleNoise(sensor, config.sample_rate_hz),
                              config.sample_rate_hz, axis, 0.0};
    try {
      sim::GenerateNoiseSeries(o, args.seed, 0, s.y);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("allan: ") + e.what());
    }
    for (double& v : s.y) v *= bias.si_to_display;
    source.axes.push_back(std::move(s));
  }
  return source;
}

// A recorded log: a header line, then time,x,y,z per line, uniformly sampled.
Source ReadRecorded(const std::filesystem::path& path) {
  std::istringstream in(ReadLogText(path));
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> t;
  Source source{{{"x", {}}, {"y", {}}, {"z", {}}}, 0.0, "as recorded"};
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::istringstream s(line);
    double v[4];
    char c1 = 0, c2 = 0, c3 = 0;
    if (!(s >> v[0] >> c1 >> v[1] >> c2 >> v[2] >> c3 >> v[3]) || c1 != ',' ||
        c2 != ',' || c3 != ',' || !std::isfinite(v[0] + v[1] + v[2] + v[3])) {
      throw ConfigError(path.string() + ":" + std::to_string(number) +
                        ": expected four finite numbers time,x,y,z");
    }
    t.push_back(v[0]);
    for (int a = 0; a < 3; ++a)
      source.axes[static_cast<std::size_t>(a)].y.push_back(v[a + 1]);
  }
  if (t.size() < 4 || !(t.back() > t.front())) {
    throw ConfigError(path.string() + ": needs at least 4 samples with increasing time");
  }
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (std::abs(t[k] - t[k - 1] - dt) > 0.01 * dt) {
      throw ConfigError(path.string() + ": sample " + std::to_string(k + 1) +
                        " breaks the uniform sampling (Allan deviation needs it)");
    }
  }
  source.sample_rate_hz = 1.0 / dt;
  return source;
}

}  // namespace

std::string RunAllan(const std::optional<StudyConfig>& config, const AllanArgs& args) {
  if (args.recorded_csv.empty() && !config) {
    throw ConfigError(
        "allan: give a study file (to generate its noise) or --recorded CSV");
  }
  const Source source = args.recorded_csv.empty() ? Generate(*config, args)
                                                  : ReadRecorded(args.recorded_csv);
  std::ostringstream csv, text;
  csv << "axis,m,tau_s,deviation,ci_low,ci_high,edf,unit\n";
  text << "overlapping Allan deviation (" << source.unit << "), 68 % intervals; "
       << source.axes.front().y.size() << " samples at " << source.sample_rate_hz
       << " Hz\n";
  for (const Series& s : source.axes) {
    AllanOptions options;
    options.sample_rate_hz = source.sample_rate_hz;
    const std::vector<AllanPoint> points = OverlappingAllanDeviation(s.y, options);
    const AllanPoint* lowest = &points.front();
    for (const AllanPoint& p : points) {
      csv << s.axis << ',' << p.m << ',' << FormatNumber(p.tau_s) << ','
          << FormatNumber(p.deviation) << ',' << FormatNumber(p.lower) << ','
          << FormatNumber(p.upper) << ',' << FormatNumber(p.edf) << ',' << source.unit
          << '\n';
      if (p.deviation < lowest->deviation) lowest = &p;
    }
    text << "  axis " << s.axis << ": minimum " << FormatNumber(lowest->deviation) << " "
         << source.unit << " at tau = " << FormatNumber(lowest->tau_s) << " s ("
         << lowest->m << " samples)\n";
  }
  EnsureDirectory(args.out_dir);
  WriteFileAtomically(args.out_dir / "allan.csv", csv.str());
  text << "wrote " << (args.out_dir / "allan.csv").string() << "\n";
  return text.str();
}

CLI::App* AddAllanCommand(CLI::App& app, AllanCommandArgs& args) {
  CLI::App* allan = app.add_subcommand(
      "allan",
      "overlapping Allan deviation, with intervals, of the noise a study file "
      "generates (raw mode) or of a recorded log; writes allan.csv");
  allan
      ->add_option("CONFIG", args.config,
                   "study file whose sensor noise is generated, or the name of a shipped "
                   "study (mpcal --list-studies)")
      ->transform(GivenOrShipped(ShippedKind::kStudy));
  allan
      ->add_option("--recorded", args.allan.recorded_csv,
                   "a recorded log instead: CSV with a header, then time [s],x,y,z")
      ->check(CLI::ExistingFile);
  WithChoices(
      allan->add_option("--sensor", args.allan.sensor, "accelerometer or gyroscope"),
      NamedChoices({sim::SensorKind::kAccelerometer, sim::SensorKind::kGyroscope},
                   SensorName));
  allan->add_option("--samples", args.allan.samples, "generated samples per axis (2^20)")
      ->transform(IntegerInRange(16, std::int64_t{1} << 30));
  allan->add_option("--seed", args.allan.seed, "seed of the generated stream")
      ->transform(IntegerInRange(0, kMaxSeed));
  allan->add_option("--out", args.out, "output folder (required)")
      ->required()
      ->check(NonEmpty());
  AddSetOption(*allan, args.overrides);
  return allan;
}

int AllanCommand(AllanCommandArgs args) {
  std::optional<StudyConfig> config;
  if (!args.config.empty()) config = LoadStudyConfig(args.config, args.overrides);
  args.allan.out_dir = args.out;
  std::vector<std::filesystem::path> inputs;
  if (config) inputs = StudyInputFiles(*config, args.config);
  if (!args.allan.recorded_csv.empty()) inputs.emplace_back(args.allan.recorded_csv);
  OutputFolder folder(args.allan.out_dir, std::move(inputs));
  folder.Claim(std::vector<std::string>{"allan.csv"});
  const Activity activity("computing the Allan deviation");
  std::cout << RunAllan(config, args.allan);
  folder.Commit();
  return kExitOk;
}

}  // namespace mpcal::experiments
