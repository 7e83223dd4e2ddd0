// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/allan_command.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/commands/internal/log_input.h"
#include "experiments/commands/internal/noise_figures.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/study_yaml.h"
#include "experiments/logs/allan.h"
#include "experiments/logs/allan_fit.h"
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
  LogSensor sensor = LogSensor::kAccelerometer;
  double si_per_unit = 0.0;  // 0: the unit is not known (imu.yaml needs SI)
};

LogSensor LogSensorOf(sim::SensorKind kind) {
  return kind == sim::SensorKind::kGyroscope ? LogSensor::kGyroscope
                                             : LogSensor::kAccelerometer;
}

const SensorStudyConfig& SensorOf(const StudyConfig& config, sim::SensorKind kind) {
  if (const SensorStudyConfig* s = FindSensor(config, kind)) return *s;
  throw ConfigError("--sensor " + std::string(SensorName(kind)) +
                    ": the study file has no such sensor section");
}

// Three axes of raw-mode noise from the sensor's model, in display units.
Source Generate(const StudyConfig& config, const AllanArgs& args) {
  const SensorStudyConfig& sensor = SensorOf(config, args.sensor);
  const ParameterLabel bias = LabelOf(sensor.kind, estimators::kBiasX);
  Source source{.axes = {},
                .sample_rate_hz = config.sample_rate_hz,
                .unit = std::string(bias.unit),
                .sensor = LogSensorOf(sensor.kind),
                .si_per_unit = 1.0 / bias.si_to_display};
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

// The step beyond which a recorded log is not uniformly sampled, in its median
// periods: timestamp jitter (+-10 % at 100 Hz) passes, a dropped sample does not.
constexpr double kMaxStepPeriods = 1.5;

// A recorded log (commands/internal/log_input.h), uniformly sampled: the rows are
// taken at (N - 1) / (t_last - t_first), their timestamps' jitter ignored.
Source ReadRecorded(const AllanArgs& args) {
  const LogSensor sensor = LogSensorOf(args.sensor);
  const LogInput input = ReadLogInput({.log = args.recorded_csv.string(),
                                       .columns = args.columns,
                                       .gyro_log = {},
                                       .gyro_columns = {},
                                       .time_unit = args.time_unit,
                                       .sample_rate_hz = args.sample_rate_hz},
                                      std::array{sensor}, false);
  const RecordedLog& log = input.log;
  const std::string& path = log.path;
  if (log.t.size() < 4) {
    throw ConfigError(path + ": " + std::to_string(log.t.size()) +
                      " rows; the Allan deviation needs 4 at least");
  }
  std::vector<double> dt(log.t.size() - 1);
  for (std::size_t k = 1; k < log.t.size(); ++k) dt[k - 1] = log.t[k] - log.t[k - 1];
  std::vector<double> sorted = dt;
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  for (std::size_t k = 0; k < dt.size(); ++k) {
    if (dt[k] > kMaxStepPeriods * *middle) {
      throw ConfigError(path + ":" + std::to_string(log.line[k + 1]) + ": a step of " +
                        NumberText(dt[k]) + " s after line " +
                        std::to_string(log.line[k]) + ", " + NumberText(dt[k] / *middle) +
                        " median periods: samples are missing, and the Allan deviation "
                        "needs a uniformly sampled record (split the log there)");
    }
  }
  const std::optional<LogUnit> unit = UnitOf(input, 0, sensor, args.units, "--units");
  Source source{.axes = {{"x", {}}, {"y", {}}, {"z", {}}},
                .sample_rate_hz = 0.0,
                .unit = unit ? std::string(LogUnitName(*unit)) : "as recorded",
                .sensor = sensor,
                .si_per_unit = 0.0};
  if (unit && *unit != LogUnit::kCounts) {
    source.si_per_unit = MakeLogScale(sensor, *unit, {}, {}).gain[0];
  }
  for (const Eigen::Vector3d& reading : log.series.front()) {
    for (int a = 0; a < 3; ++a)
      source.axes[static_cast<std::size_t>(a)].y.push_back(reading[a]);
  }
  source.sample_rate_hz =
      static_cast<double>(log.t.size() - 1) / (log.t.back() - log.t.front());
  return source;
}

}  // namespace

std::string RunAllan(const std::optional<StudyConfig>& config, const AllanArgs& args) {
  if (args.recorded_csv.empty() && !config) {
    throw ConfigError(
        "allan: give a study file (to generate its noise) or --recorded CSV");
  }
  const Source source =
      args.recorded_csv.empty() ? Generate(*config, args) : ReadRecorded(args);
  std::ostringstream csv, text;
  csv << "axis,m,tau_s,deviation,ci_low,ci_high,edf,unit\n";
  text << "overlapping Allan deviation (" << source.unit << "), 68 % intervals; "
       << source.axes.front().y.size() << " samples at " << source.sample_rate_hz
       << " Hz\n";
  std::array<AxisNoise, 3> noise;
  for (std::size_t a = 0; a < source.axes.size(); ++a) {
    const Series& s = source.axes[a];
    AllanOptions options;
    options.sample_rate_hz = source.sample_rate_hz;
    const std::vector<AllanPoint> points = OverlappingAllanDeviation(s.y, options);
    noise[a] = {.axis = s.axis,
                .fit = FitAllanNoise(points, static_cast<std::int64_t>(s.y.size()))};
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
         << lowest->m << " samples); N = " << FormatNumber(noise[a].fit.white.value)
         << " +- " << FormatNumber(noise[a].fit.white.sigma)
         << ", K = " << FormatNumber(noise[a].fit.random_walk.value) << " +- "
         << FormatNumber(noise[a].fit.random_walk.sigma) << "\n";
  }
  EnsureDirectory(args.out_dir);
  WriteFileAtomically(args.out_dir / "allan.csv", csv.str());
  WriteFileAtomically(args.out_dir / "noise.csv", NoiseCsv(noise, source.unit));
  WriteFileAtomically(
      args.out_dir / "imu.yaml",
      source.si_per_unit > 0.0
          ? KalibrImuYaml(noise, source.sensor, source.si_per_unit, source.sample_rate_hz,
                          "made by: mpcal allan")
          : "# the log's units are not known (no header units, no --units): imu.yaml "
            "needs SI; give --units\n");
  text << "wrote " << (args.out_dir / "allan.csv").string() << ", noise.csv, imu.yaml\n";
  return text.str();
}

CLI::App* AddAllanCommand(CLI::App& app, AllanCommandArgs& args) {
  CLI::App* allan = app.add_subcommand(
      "allan",
      "overlapping Allan deviation, with intervals, of the noise a study file "
      "generates (raw mode) or of a recorded log; writes allan.csv, the fitted "
      "white noise N, bias instability B and rate random walk K with +-1 sigma "
      "(noise.csv) and a Kalibr-style imu.yaml in SI");
  allan
      ->add_option("CONFIG", args.config,
                   "study file whose sensor noise is generated, or the name of a shipped "
                   "study (mpcal --list-studies)")
      ->transform(GivenOrShipped(ShippedKind::kStudy));
  allan
      ->add_option("--recorded", args.allan.recorded_csv,
                   "a recorded log instead, read as calibrate reads one: a time and "
                   "three axes, uniformly sampled (timestamp jitter is ignored, a "
                   "missing sample refused)")
      ->check(CLI::ExistingFile);
  allan->add_option("--columns", args.allan.columns,
                    "--recorded: the time and three axes, indices or header names "
                    "(default: the --sensor's by the header's units, else 0,1,2,3)");
  AddTimeUnitOption(*allan, args.allan.time_unit);
  AddSampleRateOption(*allan, args.allan.sample_rate_hz);
  WithChoices(allan->add_option("--units", args.allan.units,
                                "--recorded: the log's units, for imu.yaml in SI: mps2, "
                                "g, mg (accelerometer), dps, rps (gyroscope); default: "
                                "the header's"),
              NamedChoices({LogUnit::kMps2, LogUnit::kG, LogUnit::kMg, LogUnit::kDps,
                            LogUnit::kRps},
                           LogUnitName));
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
  folder.Claim(std::vector<std::string>{"allan.csv", "noise.csv", "imu.yaml"});
  const Activity activity("computing the Allan deviation");
  std::cout << RunAllan(config, args.allan);
  folder.Commit();
  return kExitOk;
}

}  // namespace mpcal::experiments
