// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/internal/log_input.h"

#include <sstream>

#include "estimators/base/config_error.h"
#include "experiments/commands/cli.h"
#include "experiments/commands/internal/flag_choices.h"
#include "experiments/logs/glitches.h"
#include "experiments/logs/log_alignment.h"
#include "experiments/logs/time_unit.h"

namespace mpcal::experiments {
namespace {

constexpr char kFirstColumns[] = "0,1,2,3";
constexpr char kImuSecondColumns[] = "0,4,5,6";
// A log without a time column, at --sample-rate-hz: its rows hold the axes alone.
constexpr char kFirstAxes[] = "0,1,2";
constexpr char kImuSecondAxes[] = "3,4,5";

// "t,ax,ay,az,gx,gy,gz" -> the accelerometer's "t,ax,ay,az" and the gyroscope's
// "t,gx,gy,gz"; at a sample rate also "ax,ay,az,gx,gy,gz" (no time column).
std::vector<std::string> SplitImuColumns(const std::string& spec, bool by_rate) {
  std::vector<std::string> entries;
  std::stringstream in(spec);
  for (std::string entry; std::getline(in, entry, ',');) entries.push_back(entry);
  if (by_rate && entries.size() == 6 && spec.back() != ',') {
    return {entries[0] + "," + entries[1] + "," + entries[2],
            entries[3] + "," + entries[4] + "," + entries[5]};
  }
  if (entries.size() != 7 || spec.back() == ',') {
    throw ConfigError("--columns '" + spec +
                      "': --sensor imu takes the time and six axes, accelerometer "
                      "first (t,ax,ay,az,gx,gy,gz; with --sample-rate-hz, or the six "
                      "axes alone); with --gyro-log, the time and three axes of each "
                      "file");
  }
  return {entries[0] + "," + entries[1] + "," + entries[2] + "," + entries[3],
          entries[0] + "," + entries[4] + "," + entries[5] + "," + entries[6]};
}

// The specs of `sensors` in one file: given, by the header's units (each sensor's
// found), or the first columns (at a sample rate, rows of three fields a sensor: the
// axes alone).
std::vector<std::string> SpecsOf(const std::string& columns, const LogHeader& header,
                                 std::span<const LogSensor> sensors, bool by_rate,
                                 std::vector<std::string>& notes) {
  if (!columns.empty()) {
    return sensors.size() == 2 ? SplitImuColumns(columns, by_rate)
                               : std::vector<std::string>{columns};
  }
  if (by_rate && header.width == 3 * sensors.size()) {
    if (sensors.size() == 2) return {kFirstAxes, kImuSecondAxes};
    return {kFirstAxes};
  }
  std::vector<std::string> by_unit;
  for (const LogSensor sensor : sensors) {
    if (const std::optional<std::string> spec = ColumnsByUnit(header, sensor)) {
      by_unit.push_back(*spec);
    }
  }
  if (by_unit.size() == sensors.size()) {
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      notes.push_back("the " + std::string(LogSensorName(sensors[s])) + "'s columns " +
                      by_unit[s] + " by the units of the header (line " +
                      std::to_string(header.line) + ")");
    }
    return by_unit;
  }
  if (sensors.size() == 2) return {kFirstColumns, kImuSecondColumns};
  return {kFirstColumns};
}

// Reads one file; its glitches dropped (and noted, named after `file` when given).
RecordedLog ReadOne(const std::string& path, const std::string& columns,
                    std::span<const LogSensor> sensors, const LogInputFlags& flags,
                    bool drop_glitches, std::vector<std::string>& specs,
                    std::vector<AxisUnits>& axes, std::vector<std::string>& notes) {
  const std::string text = ReadLogText(path);
  const LogHeader header = ParseLogHeader(text, path);
  const bool by_rate = flags.sample_rate_hz.has_value();
  const std::vector<std::string> mine = SpecsOf(columns, header, sensors, by_rate, notes);
  RecordedLog log =
      ParseRecordedLog(text, path, mine,
                       {.unit = flags.time_unit, .sample_rate_hz = flags.sample_rate_hz});
  specs.insert(specs.end(), mine.begin(), mine.end());
  for (std::size_t s = 0; s < mine.size(); ++s) axes.push_back(AxisUnitsOf(log, s));
  if (log.time_unit.origin != TimeUnitOrigin::kGiven &&
      log.time_unit.unit != TimeUnit::kSeconds) {
    notes.push_back(path + ": the time column is read in " + TimeUnitText(log.time_unit) +
                    "; give --time-unit if it is not");
  }
  if (drop_glitches) {
    const std::string prefix = flags.gyro_log.empty() ? "" : path + ": ";
    for (const Glitch& g : DropGlitches(log)) notes.push_back(prefix + GlitchNote(g));
  }
  return log;
}

}  // namespace

LogInput ReadLogInput(const LogInputFlags& flags, std::span<const LogSensor> sensors,
                      bool drop_glitches) {
  LogInput input;
  if (flags.gyro_log.empty()) {
    if (!flags.gyro_columns.empty()) {
      throw ConfigError("--gyro-columns names the columns of --gyro-log, not given");
    }
    input.log = ReadOne(flags.log, flags.columns, sensors, flags, drop_glitches,
                        input.specs, input.axes, input.notes);
    return input;
  }
  if (sensors.size() != 2) {
    throw ConfigError("--gyro-log '" + flags.gyro_log +
                      "': a gyroscope's own file is for --sensor imu");
  }
  input.log = ReadOne(flags.log, flags.columns, sensors.subspan(0, 1), flags,
                      drop_glitches, input.specs, input.axes, input.notes);
  const RecordedLog gyro =
      ReadOne(flags.gyro_log, flags.gyro_columns, sensors.subspan(1), flags,
              drop_glitches, input.specs, input.axes, input.notes);
  input.gyro_file = {.path = gyro.path, .bytes = gyro.bytes, .sha256 = gyro.sha256};
  const std::size_t rows = input.log.t.size();
  AppendInterpolated(input.log, gyro);
  input.notes.push_back(flags.gyro_log +
                        ": the gyroscope interpolated linearly onto the " +
                        "accelerometer's times (" + std::to_string(input.log.t.size()) +
                        " of its " + std::to_string(rows) + " rows within both logs)");
  return input;
}

CLI::Option* AddTimeUnitOption(CLI::App& command, std::optional<TimeUnit>& time_unit) {
  return WithChoices(
      command.add_option("--time-unit", time_unit,
                         "the unit of the time column: s, ms, us or ns (default: the "
                         "header's, '[ns]', else detected from the median period: s "
                         "when that is a rate of 1 Hz to 100 kHz, else the unit that "
                         "makes it 5 Hz to 5 kHz)"),
      NamedChoices({TimeUnit::kSeconds, TimeUnit::kMilliseconds, TimeUnit::kMicroseconds,
                    TimeUnit::kNanoseconds},
                   TimeUnitName));
}

CLI::Option* AddSampleRateOption(CLI::App& command, std::optional<double>& rate_hz) {
  return command
      .add_option("--sample-rate-hz", rate_hz,
                  "the rate of a log without times: its first column a sample index "
                  "(n_samples, counting by 1: t = n / R) or no time column at all "
                  "(t = row / R; --columns names the axes alone, e.g. ax,ay,az); "
                  "not with a time column or --time-unit")
      ->check(DecimalInRange(kMinRateHz, kMaxRateHz));
}

std::optional<LogUnit> UnitOf(const LogInput& input, std::size_t s, LogSensor sensor,
                              std::optional<LogUnit> given, std::string_view flag) {
  if (given) return given;
  return DeclaredUnit(input.axes.at(s), sensor, flag);
}

}  // namespace mpcal::experiments
