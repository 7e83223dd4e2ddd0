// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/apply_calibration.h"

#include <algorithm>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "experiments/calibration/header_units.h"
#include "experiments/logs/log_text.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

namespace {

std::vector<std::string> ColumnSpecs(std::span<const AppliedCalibration> calibrations,
                                     const std::string& columns) {
  if (!columns.empty() && calibrations.size() != 1) {
    throw ConfigError(
        "--columns is for a one-sensor calibration; an IMU file's "
        "accelerometer and gyroscope keep their own");
  }
  if (calibrations.size() == 2 && calibrations[0].columns == calibrations[1].columns) {
    throw ConfigError(
        "the calibration's accelerometer and gyroscope both read columns '" +
        calibrations[0].columns +
        "' (each of its own file: it was made with --gyro-log): correct one "
        "sensor at a time, --sensor accelerometer or --sensor gyroscope, "
        "with --columns for this log's");
  }
  std::vector<std::string> specs;
  for (const AppliedCalibration& c : calibrations) {
    specs.push_back(columns.empty() ? c.columns : columns);
  }
  return specs;
}

// The comment `mpcal apply` writes before the rows of a log it corrected (below).
constexpr std::string_view kAppliedMarker = ": x = matrix (l - offset) in ";
constexpr std::string_view kMadeBy = "# made by: ";

// Refuses a log `mpcal apply` wrote: its readings are in SI already, and correcting
// them again gives nonsense (counts' offset subtracted from m/s^2).
void RefuseCalibratedLog(std::string_view text, const std::string& source) {
  std::string made_by;
  int number = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view line = text.substr(at, end - at);
    at = end + 1;
    ++number;
    if (line.empty() || line.front() != '#') break;  // the comments before the rows
    if (line.starts_with(kMadeBy)) made_by = std::string(line.substr(kMadeBy.size()));
    if (line.find(kAppliedMarker) == std::string_view::npos) continue;
    throw ConfigError(source + ":" + std::to_string(number) +
                      ": the log is already calibrated" +
                      (made_by.empty() ? "" : " by '" + made_by + "'") +
                      " (its comment '" + std::string(line) +
                      "'): apply corrects the raw log the calibration was made from");
  }
}

// Beyond this factor of the calibration's gravity (either way) the median norm of
// the corrected accelerometer readings says the log is not one this calibration
// applies to: at rest and by hand the norm stays near K.
constexpr double kMaxNormOverGravity = 4.0;

void CheckInRange(const AppliedCalibration& c, std::vector<double> norms,
                  const std::string& source) {
  if (c.sensor != LogSensor::kAccelerometer || !c.gravity_mps2 || norms.empty()) return;
  const auto middle = norms.begin() + static_cast<std::ptrdiff_t>(norms.size() / 2);
  std::nth_element(norms.begin(), middle, norms.end());
  const double ratio = *middle / *c.gravity_mps2;
  if (ratio <= kMaxNormOverGravity && ratio >= 1.0 / kMaxNormOverGravity) return;
  throw ConfigError(source +
                    ": the corrected accelerometer readings have a median norm "
                    "of " +
                    ReadableNumber(*middle) + " m/s^2, " + ReadableNumber(ratio) +
                    " times the calibration's gravity " + NumberText(*c.gravity_mps2) +
                    ": far outside what it was calibrated on (is this log in " +
                    c.log_unit + ", raw, from this sensor?)");
}

// Refuses a log whose header declares (EuRoC's and Kalibr's "w_RS_S_x [rad s^-1]")
// another unit for the calibration's columns than the log it was made from, or a unit
// of the other sensor: counts' offset subtracted from m/s^2, or a gyroscope's
// correction on an accelerometer's columns, gives nonsense. Compared only when the
// three columns declare one unit of the table (header_units.h) and the calibration
// names one (an imucal file without from_unit does not).
void CheckDeclaredUnit(const AppliedCalibration& c, const RecordedLog& log,
                       std::size_t series) {
  const AxisUnits axes = AxisUnitsOf(log, series);
  const std::optional<LogUnit> calibrated = LogUnitNamed(c.log_unit);
  const std::optional<LogUnit> declared = LogUnitNamed(axes.units[0]);
  for (const std::string& unit : axes.units) {
    if (!declared || LogUnitNamed(unit) != declared) return;
  }
  if (!calibrated || *declared == *calibrated) return;
  throw ConfigError(axes.path + ": its header declares the " +
                    std::string(LogSensorName(c.sensor)) + "'s columns " + axes.names[0] +
                    ", " + axes.names[1] + ", " + axes.names[2] + " in " + axes.units[0] +
                    " (" + std::string(LogUnitName(*declared)) +
                    "), and the calibration was made from a log in " + c.log_unit +
                    ": apply it to a log in the units it was made from, or "
                    "calibrate this one");
}

// The header as fields "name [unit]" between commas.
std::string HeaderText(const RecordedLog& log) {
  std::string text;
  for (std::size_t k = 0; k < log.header.size(); ++k) {
    text += (k ? "," : "") + log.header[k];
    if (!log.units[k].empty()) text += " [" + log.units[k] + "]";
  }
  return text;
}

}  // namespace

std::string ApplyCalibration(std::span<const AppliedCalibration> calibrations,
                             std::string_view log_text, const std::string& source,
                             const std::string& columns, const std::string& made_by,
                             const LogTiming& timing) {
  RefuseCalibratedLog(log_text, source);
  const RecordedLog log =
      ParseRecordedLog(log_text, source, ColumnSpecs(calibrations, columns), timing);
  for (std::size_t s = 0; s < calibrations.size(); ++s) {
    CheckDeclaredUnit(calibrations[s], log, s);
  }
  std::vector<std::vector<double>> norms(calibrations.size());
  std::ostringstream out;
  out << "# " << made_by << "\n";
  for (std::size_t s = 0; s < calibrations.size(); ++s) {
    const LogColumns& c = log.columns[s];
    out << "# columns " << c.axes[0] << ", " << c.axes[1] << ", " << c.axes[2]
        << ": x = matrix (l - offset) in " << SiUnitName(calibrations[s].sensor)
        << " (from " << calibrations[s].log_unit << ")\n";
  }
  log_text::LineReader lines(log_text);
  log_text::DataLine line;
  std::vector<std::string_view> fields;
  std::size_t row = 0;
  if (log.header_in_comment) out << "#" << HeaderText(log) << "\n";
  bool header_pending = !log.header.empty() && !log.header_in_comment;
  while (lines.Next(line, source)) {
    log_text::SplitFields(line.text, fields, log.separator);
    std::vector<std::string> cells(fields.begin(), fields.end());
    if (header_pending) {
      header_pending = false;  // the header line, as written
    } else {
      for (std::size_t s = 0; s < calibrations.size(); ++s) {
        const AppliedCalibration& calibration = calibrations[s];
        const Eigen::Vector3d x =
            calibration.matrix * (log.series[s][row] - calibration.offset);
        norms[s].push_back(x.norm());
        if (!x.allFinite()) {
          throw ConfigError(source + ":" + std::to_string(line.number) +
                            ": the calibrated reading overflows (matrix (l - offset) is "
                            "not finite): is the calibration for this log's units?");
        }
        const LogColumns& c = log.columns[s];
        for (int a = 0; a < 3; ++a) {
          cells[static_cast<std::size_t>(c.axes[static_cast<std::size_t>(a)])] =
              FormatNumber(x[a]);
        }
      }
      ++row;
    }
    for (std::size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
    out << '\n';
  }
  for (std::size_t s = 0; s < calibrations.size(); ++s) {
    CheckInRange(calibrations[s], std::move(norms[s]), source);
  }
  return out.str();
}

}  // namespace mpcal::experiments
