// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/simulate_log_command.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "estimators/base/activity.h"
#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/model/unit_vector.h"
#include "experiments/commands/shipped_files.h"
#include "experiments/config/study_yaml.h"
#include "experiments/logs/imucal_sections.h"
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
  if (const auto* a = FindSensor(c, sim::SensorKind::kAccelerometer)) {
    o.gravity_mps2 = a->reference;
    o.mounting_rotation_rad = a->mounting_rotation_rad;
  }
  o.positions = c.positions;
  o.samples_per_position = c.samples_per_position;
  o.sample_rate_hz = c.sample_rate_hz;
  const SensorStudyConfig* g = FindSensor(c, sim::SensorKind::kGyroscope);
  if (g != nullptr) o.gyroscope_rotation_rad = g->frame_rotation_rad;
  // MMPM's dwells turn on the table; a gyroscope from its own log (integration,
  // known angles) keeps them static, as its trials' logs do.
  if (g != nullptr && g->method == estimators::Method::kNorm && !g->from_log()) {
    o.turntable_rate_radps = g->reference;
    o.both_directions = g->rig.both_directions;
  }
  o.motion = {c.log.initial_static_s, c.log.motion_s, c.log.handheld_rad, c.log.twist_rad,
              c.log.timestamp_jitter};
  o.misfits = {
      .latitude_rad = c.log.latitude_rad,
      .gyroscope_time_offset_s = -c.log.gyroscope_late_s,  // its sample k at t_k - late
      .gyroscope_full_scale_radps = c.log.gyroscope_full_scale_radps};
  if (c.log.known_angle_turn_rad) {
    o.known_angle_turns = sim::LogTurns{.angle_rad = *c.log.known_angle_turn_rad,
                                        .turn_s = c.log.known_angle_turn_s,
                                        .both_senses = c.log.known_angle_both_senses};
  }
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

// The rows of one piece of the log.
std::string LogRows(const sim::LogChunk& c, const LogSettings& log) {
  const double acc_counts = log.accelerometer_counts_per_mps2;
  const double gyro_counts = log.gyroscope_counts_per_dps * kDegPerRad;  // per rad/s
  std::ostringstream out;
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    out << NumberText(c.t[k]);
    for (int a = 0; a < 3; ++a) {
      out << ',' << Cell(c.accelerometer[k][a], acc_counts, log, 1.0);
    }
    for (int a = 0; a < 3; ++a) {
      out << ',' << Cell(c.gyroscope[k][a], gyro_counts, log, kDegPerRad);
    }
    out << '\n';
  }
  return out.str();
}

// The time of every segment's first and last sample, picked from the pieces as they
// pass (the segments cover the log in order).
class SegmentTimes {
 public:
  explicit SegmentTimes(const std::vector<sim::LogSegment>& segments)
      : segments_(segments), first_(segments.size()), last_(segments.size()) {}

  void Pick(const sim::LogChunk& c) {
    const std::int64_t end = c.first + static_cast<std::int64_t>(c.t.size());
    for (; begins_ < segments_.size() && segments_[begins_].begin < end; ++begins_) {
      first_[begins_] = c.t[static_cast<std::size_t>(segments_[begins_].begin - c.first)];
    }
    for (; ends_ < segments_.size() && segments_[ends_].end <= end; ++ends_) {
      last_[ends_] = c.t[static_cast<std::size_t>(segments_[ends_].end - 1 - c.first)];
    }
  }
  double first(std::size_t i) const { return first_[i]; }
  double last(std::size_t i) const { return last_[i]; }

 private:
  const std::vector<sim::LogSegment>& segments_;
  std::vector<double> first_, last_;
  std::size_t begins_ = 0, ends_ = 0;
};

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

json SegmentsJson(const std::vector<sim::LogSegment>& segments, const SegmentTimes& t) {
  json list = json::array();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const sim::LogSegment& g = segments[i];
    const char* kind = g.kind == sim::LogSegment::kStatic     ? "static"
                       : g.kind == sim::LogSegment::kRotating ? "rotating"
                       : g.kind == sim::LogSegment::kTurn     ? "turn"
                                                              : "moving";
    list.push_back({{"kind", kind},
                    {"begin", g.begin},
                    {"end", g.end},
                    {"t_start_s", t.first(i)},
                    {"t_end_s", t.last(i)},
                    {"position", g.position},
                    {"up", Vector(g.up)},
                    {"rate_dps", RadToDeg(g.rate_radps)},
                    {"turn_deg", Vector(g.turn_rad * kDegPerRad)}});
  }
  return list;
}

[[noreturn]] void RefuseSections(const std::string& source, const std::string& why) {
  throw ConfigError(source + ": simulate-log --sections: " + why);
}

// The face a pose's direction is, within kUnitVectorTolerance: its section's axis
// and sign, or none.
std::optional<ImucalSection> FaceOf(const Eigen::Vector3d& u) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const int sign : {1, -1}) {
      if ((u - sign * Eigen::Vector3d::Unit(axis)).norm() >
          estimators::kUnitVectorTolerance)
        continue;
      return ImucalSection{.name = std::string(1, "xyz"[axis]) + (sign > 0 ? "_p" : "_a"),
                           .axis = axis,
                           .sign = sign};
    }
  }
  return std::nullopt;
}

// --sections naming the log or its truth would write the section list over them.
void RefuseSectionsOverOwnOutput(const std::filesystem::path& sections,
                                 std::initializer_list<std::filesystem::path> outputs) {
  for (const std::filesystem::path& output : outputs) {
    if (std::filesystem::weakly_canonical(sections) !=
        std::filesystem::weakly_canonical(output)) {
      continue;
    }
    throw ConfigError("--sections '" + sections.string() + "' is the file '" +
                      output.string() +
                      "' this command writes too: give the section list another path");
  }
}

}  // namespace

std::string RestSectionsJson(const StudyConfig& config, const std::string& source,
                             std::uint64_t seed) {
  const sim::LogOptions options = Options(config);
  if (options.turntable_rate_radps)
    RefuseSections(source, "the dwells turn on a turntable: no rests");
  const std::vector<Eigen::Vector3d>& u = options.positions.directions;
  std::vector<ImucalSection> sections;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const std::optional<ImucalSection> face = FaceOf(u[k]);
    if (!face) {
      RefuseSections(source, "positions: position " + std::to_string(k) + " " +
                                 VectorText(u[k]) +
                                 " is not one of the six faces +-x, +-y, +-z");
    }
    for (const ImucalSection& s : sections) {
      if (s.name == face->name)
        RefuseSections(source, "positions: the face " + s.name + " twice");
    }
    sections.push_back(*face);
  }
  if (sections.size() != 6) {
    RefuseSections(source, "positions: " + std::to_string(sections.size()) +
                               " poses, not the six faces");
  }
  std::optional<sim::LogTrajectory> trajectory;
  try {
    trajectory.emplace(options, seed);
  } catch (const sim::LogOptionsError& e) {
    ThrowAtStudyKey(e, source);
  }
  if (options.known_angle_turns && options.known_angle_turns->both_senses) {
    RefuseSections(source,
                   "log.known_angle_both_senses: imucal's section list has one rotation "
                   "per axis (calibrate finds both senses between the rests without it)");
  }
  // Each face: its first run of static segments (the dwell; the rest after a turn is
  // not the face's). Each turn: its own samples (sections may not overlap), whose
  // integral misses the turn's first and last half sample, ~35 (1 / 2U)^4 theta
  // each (sim/log_generator.h: turn; 1e-10 of a 4 s turn at 100 Hz).
  std::vector<bool> face_done(sections.size(), false);
  bool in_rest = false;
  std::size_t rest_at = 0;  // the position of the run of rests last seen
  for (const sim::LogSegment& g : trajectory->segments()) {
    const bool rest = g.kind == sim::LogSegment::kStatic;
    const auto k = static_cast<std::size_t>(g.position);
    if (!rest && in_rest) face_done[rest_at] = true;
    if (rest && !face_done[k]) {
      if (!in_rest) sections[k].start = g.begin;
      sections[k].end = g.end;
    }
    if (rest) rest_at = k;
    in_rest = rest;
    if (g.kind != sim::LogSegment::kTurn) continue;
    int axis = 0;
    g.turn_rad.cwiseAbs().maxCoeff(&axis);
    sections.push_back({.name = std::string(1, "xyz"[axis]) + "_rot",
                        .axis = axis,
                        .sign = 0,
                        .start = g.begin,
                        .end = g.end});
  }
  std::sort(
      sections.begin(), sections.end(),
      [](const ImucalSection& a, const ImucalSection& b) { return a.start < b.start; });
  return ImucalSectionsJson(sections);
}

std::string WriteSimulatedLog(const StudyConfig& config, const std::string& source,
                              std::uint64_t seed, const std::string& made_by,
                              const std::function<void(std::string_view)>& write) {
  const sim::LogOptions options = Options(config);
  const LogSettings& log = config.log;
  const std::string head = LogHead(log, made_by);
  std::optional<sim::LogGenerator> generator;
  try {
    CheckLogLines(options, seed, head, source);
    generator.emplace(options, seed);
  } catch (const sim::LogOptionsError& e) {
    ThrowAtStudyKey(e, source);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": simulate-log: " + e.what());
  }
  write(head);
  SegmentTimes times(generator->segments());
  while (const std::optional<sim::LogChunk> chunk = generator->Next()) {
    times.Pick(*chunk);
    write(LogRows(*chunk, log));
  }
  json truth = {
      {"study", source},
      {"seed", seed},
      {"samples", generator->num_samples()},
      {"units", log.adc_offset_counts ? "counts" : "mps2 and dps"},
      {"accelerometer", SensorTruthJson(options.accelerometer, 1.0,
                                        log.accelerometer_counts_per_mps2, log)},
      {"gyroscope", SensorTruthJson(options.gyroscope, kDegPerRad,
                                    log.gyroscope_counts_per_dps * kDegPerRad, log)},
      {"segments", SegmentsJson(generator->segments(), times)},
      {"made_by", made_by}};
  truth["gyroscope"]["frame_rotation_deg"] =
      Vector(options.gyroscope_rotation_rad * kDegPerRad);
  truth["accelerometer"]["mounting_rotation_deg"] =
      Vector(options.mounting_rotation_rad * kDegPerRad);
  if (log.adc_offset_counts) {
    truth["adc"] = {{"offset_counts", *log.adc_offset_counts},
                    {"accelerometer_counts_per_mps2", log.accelerometer_counts_per_mps2},
                    {"gyroscope_counts_per_dps", log.gyroscope_counts_per_dps}};
  }
  return truth.dump(2) + "\n";
}

SimulatedLogFiles SimulateLog(const StudyConfig& config, const std::string& source,
                              std::uint64_t seed, const std::string& made_by) {
  SimulatedLogFiles files;
  files.truth_json = WriteSimulatedLog(config, source, seed, made_by,
                                       [&](std::string_view text) { files.log += text; });
  return files;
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
  c->add_option("--sections", args.sections,
                "also write the rests as imucal's section list (JSON, sample indices) "
                "to this file, for calibrate --intervals: a study whose positions are "
                "the six faces")
      ->check(NonEmpty());
  AddSetOption(*c, args.study.overrides);
  return c;
}

int SimulateLogCommand(const SimulateLogArgs& args) {
  const StudyConfig config = LoadStudyConfig(args.study.config, args.study.overrides);
  const std::uint64_t seed = args.seed_given ? args.seed : config.seed;
  const std::filesystem::path out(args.study.out);
  const std::filesystem::path truth = TruthPath(out);
  const std::vector<std::filesystem::path> inputs =
      StudyInputFiles(config, args.study.config);
  RefuseInputAsOutput(out, inputs);
  RefuseInputAsOutput(truth, inputs);
  const std::filesystem::path sections(args.sections);
  if (!args.sections.empty()) {
    RefuseInputAsOutput(sections, inputs);
    RefuseSectionsOverOwnOutput(sections, {out, truth});
  }
  RefuseSpecialFileWithSiblings(out, "the truth (" + truth.filename().string() + ")");
  const Activity activity(
      "simulating the log of study '" + config.name + "' into '" + out.string() +
      "' (positions: " + config.positions.name +
      ", samples_per_position: " + std::to_string(config.samples_per_position) + ")");
  const std::string sections_json =
      args.sections.empty() ? "" : RestSectionsJson(config, args.study.config, seed);
  // Row by row into the file, opened once the study is known to make a log: memory
  // does not grow with the log's length.
  std::optional<AtomicFileWriter> log;
  const std::string truth_json = WriteSimulatedLog(
      config, args.study.config, seed, "made by: " + args.command_line,
      [&](std::string_view text) {
        if (!log) {
          EnsureDirectory(out.parent_path().empty() ? "." : out.parent_path());
          log.emplace(out);
        }
        log->Write(text);
      });
  log->Commit();
  WriteFileAtomically(truth, truth_json);
  if (!args.sections.empty()) WriteFileAtomically(sections, sections_json);
  std::cout << "wrote " << out.string() << " and " << truth.string()
            << (args.sections.empty() ? "" : " and " + sections.string()) << "\n";
  return kExitOk;
}

}  // namespace mpcal::experiments
