// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal apply`: a recorded log corrected by a calibration: every data row kept, its
// time and every other column as written, the sensor's three columns replaced by
// x = matrix (l - offset) in SI (m/s^2 or rad/s), %.9g.

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "estimators/base/config_error.h"
#include "experiments/calibration/calibration_file.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

// The corrected text of `log_text` (read from `source`, with each calibration's
// column spec; `columns` replaces the spec of a one-sensor calibration). The log is
// checked as `mpcal calibrate` checks it (every row; ConfigError naming the line).
// An IMU file's two calibrations correct their own columns, which must not
// overlap (ConfigError naming them). Refused too (ConfigError): a log `apply` wrote
// (its own comment says so: naming the command that made it), a log whose header
// declares another unit for the calibration's columns than it was made from (naming
// both; EuRoC's "[m s^-2]", header_units.h), and an
// accelerometer's log whose corrected readings have a median norm beyond 4 times,
// or below a quarter of, the calibration's gravity (other units, another sensor). Rows
// are written comma-separated (quotes removed); the header, if any, is kept (a
// header comment as a comment); other comments are replaced by one provenance
// comment. `timing`: the time column's unit, or the log's sample rate, as
// ParseRecordedLog takes them.
std::string ApplyCalibration(std::span<const AppliedCalibration> calibrations,
                             std::string_view log_text, const std::string& source,
                             const std::string& columns, const std::string& made_by,
                             const LogTiming& timing = {});

}  // namespace mpcal::experiments
