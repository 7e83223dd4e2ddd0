#include "experiments/calibration/apply_calibration.h"

#include <sstream>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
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
  std::vector<std::string> specs;
  for (const AppliedCalibration& c : calibrations) {
    specs.push_back(columns.empty() ? c.columns : columns);
  }
  return specs;
}

void CheckNoSharedAxis(const RecordedLog& log) {
  for (std::size_t a = 0; a < log.columns.size(); ++a) {
    for (std::size_t b = a + 1; b < log.columns.size(); ++b) {
      for (const int x : log.columns[a].axes) {
        for (const int y : log.columns[b].axes) {
          if (x == y) {
            throw ConfigError(log.path + ": the two sensors' columns share column " +
                              std::to_string(x));
          }
        }
      }
    }
  }
}

}  // namespace

std::string ApplyCalibration(std::span<const AppliedCalibration> calibrations,
                             std::string_view log_text, const std::string& source,
                             const std::string& columns, const std::string& made_by) {
  const RecordedLog log =
      ParseRecordedLog(log_text, source, ColumnSpecs(calibrations, columns));
  CheckNoSharedAxis(log);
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
  bool header_pending = !log.header.empty();
  while (lines.Next(line, source)) {
    log_text::SplitFields(line.text, fields);
    std::vector<std::string> cells(fields.begin(), fields.end());
    if (header_pending) {
      header_pending = false;  // the header line, as written
    } else {
      for (std::size_t s = 0; s < calibrations.size(); ++s) {
        const AppliedCalibration& calibration = calibrations[s];
        const Eigen::Vector3d x =
            calibration.matrix * (log.series[s][row] - calibration.offset);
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
  return out.str();
}

}  // namespace mpcal::experiments
