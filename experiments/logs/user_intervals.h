#pragma once
// Intervals the user marks by hand instead of the detector: a CSV of
// "t_start_s,t_end_s" rows, in the log's time [s], with the text rules of
// experiments/logs/log_text.h ('#' comments, LF, CRLF or CR, comma or blanks) and an
// optional header line t_start_s,t_end_s.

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

// Throws ConfigError "<source>: ..." for text beyond kLogTextLimits (recorded_log.h)
// or with a NUL byte, and "<source>:<line>: <reason>": one field with a ';' (another
// separator); no rows; a header other than
// t_start_s,t_end_s; a row without exactly 2 fields; a field that is not a finite
// decimal number; start >= end; a row that starts before the one above it (out of
// order) or before it ends (overlapping).
std::vector<UserInterval> ParseUserIntervals(std::string_view text,
                                             const std::string& source);
// The same from a file (ConfigError also when it cannot be read).
std::vector<UserInterval> ReadUserIntervals(const std::filesystem::path& path);

// The samples with start_s <= t <= end_s of each interval, as interval records (kind
// static, used; the caller relabels). Throws ConfigError "<source>:<line>: ..." for an
// interval not within the log's time [t_0, t_{n-1}] or holding fewer than 2 samples.
std::vector<LogInterval> UserIntervalRecords(const std::vector<UserInterval>& intervals,
                                             std::span<const double> t,
                                             std::span<const Eigen::Vector3d> samples,
                                             const std::string& source);

}  // namespace mpcal::experiments
