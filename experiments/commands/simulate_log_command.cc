// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/simulate_log_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/config/study_yaml.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/output/output_folder.h"
#include "experiments/studies/study_log.h"
#include "sim/log_generator.h"

namespace mpcal::experiments {
namespace {

using nlohmann::json;

// A sensor of the study, or the ideal noise-free one when the study has none.
sim::SensorTruth TruthOf(const StudyConfig& c, sim::SensorKind kind) {
  const SensorStudyConfig* s = FindSensor(c, kind);
  return s ? sim::SensorTruth{s->truth, PerSampleNoise(*s, c.sample_rate_hz)}
           : sim::SensorTruth{};
}

sim::LogOptions Options(const StudyConfig& c) {
  sim::LogOptions o;
  o.accelerometer = TruthOf(c, sim::SensorKind::kAccelerometer);
  o.gyroscope = TruthOf(c, sim::SensorKind::kGyroscope);
  if (const auto* a = FindSensor(c, sim::SensorKind::kAccelerometer))
    o.gravity_mps2 = a->reference;
  o.positions = c.positions;
  o.samples_per_position = c.samples_per_position;
  o.sample_rate_hz = c.sample_rate_hz;
  const SensorStudyConfig* g = FindSensor(c, sim::SensorKind::kGyroscope);
  if (g != nullptr) o.gyroscope_rotation_rad = g->frame_rotation_rad;
  if (g != nullptr && g->method == estimators::Method::kNorm) {
    o.turntable_rate_radps = g->reference;
    o.both_directions = g->rig.both_directions;
  }
  o.motion = {c.log.initial_static_s, c.log.motion_s, c.log.handheld_rad, c.log.twist_rad,
              c.log.timestamp_jitter};
  return o;
}

// One reading as written: counts (offset + S l, rounded) or units (m/s^2, deg/s) in
// the shortest text that reads back as the same double, so that a noise-free log is
// exact and its calibration recovers the truth to rounding.
std::string Cell(double si, double counts_per_si, const LogSettings& log,
                 double si_to_unit) {
  if (log.adc_offset_counts) {
    return std::to_string(std::llround(*log.adc_offset_counts + counts_per_si * si));
  }
  return NumberText(si * si_to_unit);
}

// The comments and the header line of the log.
std::string LogHead(const LogSettings& log, const std::string& made_by) {
  return "# " + made_by + "\n# units: " +
         (log.adc_offset_counts ? "raw ADC counts"
                                : "accelerometer m/s^2, gyroscope deg/s") +
         "; the truth is in <log name>.truth.json beside it\nt,ax,ay,az,gx,gy,gz\n";
}

// The log may have no more lines than calibrate reads (kMaxLogLines): refused before
// a sample is drawn, from the trajectory's length (O(positions) to know).
void CheckLogLines(const sim::LogOptions& options, std::uint64_t seed,
                   const std::string& head, const std::string& source) {
  const auto rows =
      static_cast<std::uintmax_t>(sim::LogTrajectory(options, seed).num_samples());
  const auto lines =
      rows + static_cast<std::uintmax_t>(std::count(head.begin(), head.end(), '\n'));
  if (lines <= kMaxLogLines) return;
  throw ConfigError(source + ": simulate-log: the study's log would have " +
                    std::to_string(lines) + " lines (" + std::to_string(rows) +
                    " rows), more than the " + std::to_string(kMaxLogLines) +
                    " a log may have for calibrate: fewer positions or "
                    "samples_per_position, a shorter log.initial_static_s or "
                    "log.motion_s, or a lower sample_rate_hz");
}

std::string LogText(const sim::SyntheticLog& s, const LogSettings& log,
                    const std::string& head) {
  const double acc_counts = log.accelerometer_counts_per_mps2;
  const double gyro_counts = log.gyroscope_counts_per_dps * kDegPerRad;  // per rad/s
  std::ostringstream out;
  out << head;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    out << NumberText(s.t[k]);
    for (int a = 0; a < 3; ++a) {
      out << ',' << Cell(s.accelerometer[k][a], acc_counts, log, 1.0);
    }
    for (int a = 0; a < 3; ++a) {
      out << ',' << Cell(s.gyroscope[k][a], gyro_counts, log, kDegPerRad);
    }
    out << '\n';
  }
  return out.str();
}

json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The truth of one sensor: its parameters in the study's units, and the bias as the
// log records it (counts: offset + S b).
json SensorTruthJson(const sim::SensorTruth& t, double si_to_unit, double counts_per_si,
                     const LogSettings& log) {
  json j = {{"scale_factor", Vector(t.model.scale_factor())},
            {"bias_si", Vector(t.model.bias())},
            {"nonorthogonality_deg", Vector(t.model.theta_rad() * kDegPerRad)},
            {"white_sigma_si", t.noise.white_sigma}};
  j["bias_log_units"] =
      log.adc_offset_counts
          ? Vector((t.model.bias() * counts_per_si).array() + *log.adc_offset_counts)
          : Vector(t.model.bias() * si_to_unit);
  return j;
}

json SegmentsJson(const sim::SyntheticLog& s) {
  json segments = json::array();
  for (const sim::LogSegment& g : s.segments) {
    const char* kind = g.kind == sim::LogSegment::kStatic     ? "static"
                       : g.kind == sim::LogSegment::kRotating ? "rotating"
                                                              : "moving";
    segments.push_back({{"kind", kind},
                        {"begin", g.begin},
                        {"end", g.end},
                        {"t_start_s", s.t[static_cast<std::size_t>(g.begin)]},
                        {"t_end_s", s.t[static_cast<std::size_t>(g.end - 1)]},
                        {"position", g.position},
                        {"up", Vector(g.up)},
                        {"rate_dps", RadToDeg(g.rate_radps)}});
  }
  return segments;
}

}  // namespace

SimulatedLogFiles SimulateLog(const StudyConfig& config, const std::string& source,
                              std::uint64_t seed, const std::string& made_by) {
  const sim::LogOptions options = Options(config);
  const LogSettings& log = config.log;
  const std::string head = LogHead(log, made_by);
  sim::SyntheticLog s;
  try {
    CheckLogLines(options, seed, head, source);
    s = sim::GenerateLog(options, seed);
  } catch (const sim::LogOptionsError& e) {
    ThrowAtStudyKey(e, source);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": simulate-log: " + e.what());
  }
  json truth = {
      {"study", source},
      {"seed", seed},
      {"samples", s.t.size()},
      {"units", log.adc_offset_counts ? "counts" : "mps2 and dps"},
      {"accelerometer", SensorTruthJson(options.accelerometer, 1.0,
                                        log.accelerometer_counts_per_mps2, log)},
      {"gyroscope", SensorTruthJson(options.gyroscope, kDegPerRad,
                                    log.gyroscope_counts_per_dps * kDegPerRad, log)},
      {"segments", SegmentsJson(s)},
      {"made_by", made_by}};
  truth["gyroscope"]["frame_rotation_deg"] =
      Vector(options.gyroscope_rotation_rad * kDegPerRad);
  if (log.adc_offset_counts) {
    truth["adc"] = {{"offset_counts", *log.adc_offset_counts},
                    {"accelerometer_counts_per_mps2", log.accelerometer_counts_per_mps2},
                    {"gyroscope_counts_per_dps", log.gyroscope_counts_per_dps}};
  }
  return {LogText(s, log, head), truth.dump(2) + "\n"};
}

std::filesystem::path TruthPath(const std::filesystem::path& log) {
  std::filesystem::path truth = log;
  return truth.replace_filename(log.stem().string() + ".truth.json");
}

CLI::App* AddSimulateLogCommand(CLI::App& app, SimulateLogArgs& args) {
  CLI::App* c = app.add_subcommand(
      "simulate-log",
      "write one trial of a study as a recorded log (t,ax,ay,az,gx,gy,gz): an initial "
      "static stretch, the positions' dwells (turning, for a gyroscope calibrated by "
      "mmpm), reorientations between them; the study's `log` section sets the motion, "
      "timestamp jitter and ADC counts; the truth beside it in <log name>.truth.json");
  c->add_option(
       "CONFIG", args.study.config,
       "study file (YAML), or the name of a shipped study (mpcal --list-studies)")
      ->required()
      ->transform(GivenOrShipped(ShippedKind::kStudy));
  c->add_option("--out", args.study.out,
                "the log file to write (a regular file; the truth beside it: imu.csv "
                "-> imu.truth.json)")
      ->required()
      ->check(NonEmpty());
  c->add_option("--seed", args.seed, "the trial's seed (default: the study's)")
      ->transform(IntegerInRange(0, kMaxSeed))
      ->each([&](const std::string&) { args.seed_given = true; });
  AddSetOption(*c, args.study.overrides);
  return c;
}

int SimulateLogCommand(const SimulateLogArgs& args) {
  const StudyConfig config = LoadStudyConfig(args.study.config, args.study.overrides);
  const std::uint64_t seed = args.seed_given ? args.seed : config.seed;
  std::optional<Activity> activity;
  activity.emplace("simulating the log of study '" + config.name +
                   "' (positions: " + config.positions.name + ", samples_per_position: " +
                   std::to_string(config.samples_per_position) + ")");
  const SimulatedLogFiles files =
      SimulateLog(config, args.study.config, seed, "made by: " + args.command_line);
  const std::filesystem::path out(args.study.out);
  const std::filesystem::path truth = TruthPath(out);
  const std::vector<std::filesystem::path> inputs =
      StudyInputFiles(config, args.study.config);
  RefuseInputAsOutput(out, inputs);
  RefuseInputAsOutput(truth, inputs);
  RefuseSpecialFileWithSiblings(out, "the truth (" + truth.filename().string() + ")");
  activity.emplace("writing the log to '" + out.string() + "'");
  EnsureDirectory(out.parent_path().empty() ? "." : out.parent_path());
  WriteFileAtomically(out, files.log);
  WriteFileAtomically(truth, files.truth_json);
  std::cout << "wrote " << out.string() << " and " << truth.string() << "\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
