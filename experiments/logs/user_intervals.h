// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Intervals the user gives instead of the detector's, in the log's time [s], with the
// text rules of experiments/logs/log_text.h ('#' comments, LF, CRLF or CR, comma
// or blanks), in one of two forms:
//   - rows "t_start_s,t_end_s" (marked by hand), with an optional header line
//     t_start_s,t_end_s;
//   - the intervals.csv of `mpcal calibrate` (a header naming start_s, end_s and
//     used among its columns): the rows with used = true, so that a calibration can
//     be repeated on the intervals it used (or on a copy with some set to false).
//     calibrate writes each time as the shortest text that reads back as the same
//     double, so each interval selects again exactly the samples it was made of.

#include <Eigen/Core>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/static_intervals.h"

namespace mpcal::experiments {

struct UserInterval {
  double start_s = 0.0;
  double end_s = 0.0;
  int line = 0;  // in the file, for messages
};

// The intervals of one file, and the file's name for messages.
struct UserIntervalFile {
  std::string source;
  std::vector<UserInterval> intervals;
};

// Throws ConfigError "<source>: ..." for text beyond kLogTextLimits (recorded_log.h)
// or with a NUL byte, and "<source>:<line>: <reason>": one field with a ';' (another
// separator); no rows (calibrate's form: none
// used); a header of neither form; a row without exactly 2 fields (calibrate's form:
// fewer than its header's up to used); a time that is not a finite decimal number; a
// used that is neither true nor false; start >= end; a row that starts before the one
// above it (out of order) or before it ends (overlapping).
std::vector<UserInterval> ParseUserIntervals(std::string_view text,
                                             const std::string& source);
// The same from a file (ConfigError also when it cannot be read).
UserIntervalFile ReadUserIntervals(const std::filesystem::path& path);

// The samples with start_s <= t <= end_s of each interval, as interval records (kind
// static, used; the caller relabels). Throws ConfigError "<file>:<line>: ..." naming
// the intervals' file, its line and the log (`log_source`) for an interval not within
// the log's time [t_0, t_{n-1}] or holding fewer than 2 samples.
std::vector<LogInterval> UserIntervalRecords(const UserIntervalFile& file,
                                             std::span<const double> t,
                                             std::span<const Eigen::Vector3d> samples,
                                             const std::string& log_source);

}  // namespace mpcal::experiments
