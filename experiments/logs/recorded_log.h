// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A recorded sensor log as text: one row per sample, a time column and the sensor's
// three axes as written (counts, or whatever the logger wrote: no unit conversion of
// the axes here; the time is converted to seconds, time_unit.h).
//
// The text (experiments/logs/log_text.h): comma-, semicolon- or whitespace-separated
// fields (one separator a file), '#' comments, LF, CRLF or CR, blank lines skipped.
// An optional header line of column names: the first line with data, when every field
// is a name [A-Za-z_][A-Za-z0-9_]*, quoted or not, each with an optional unit in
// brackets ("ax [m s^-2]"); or, as EuRoC and Kalibr write it, the comment line just
// before the first row ("#timestamp [ns],w_RS_S_x [rad s^-1],..."), when it has as
// many such fields as the row and at least one of them a unit. Every row has as many
// fields as the first (the header, if there is one). The columns a spec selects must
// hold decimal numbers (log_text::ParseDecimal: finite, no hex, no inf or nan, within
// the range of a double; a decimal point, not a comma); the others are counted, not
// read. Time increases strictly from row to row.
//
// A column spec "t,x,y,z" names the time column and three axes, each a 0-based column
// index or a header name: "0,1,2,3", "0,4,5,6", "time,gx,gy,gz". Several specs read
// one file once (an IMU log t,ax,ay,az,gx,gy,gz for both sensors); all name the same
// time column, and no axis is in two of them (each sensor reads its own columns). An
// empty spec, or none, is the first four columns: "0,1,2,3".
//
// A log without times (sample_index.h), with a sample rate R given: the spec's time
// column holds a sample index (t = n / R), or the spec names three axes and no time
// ("ax,ay,az": t = row / R; the default when the rows have three fields).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/text_file.h"
#include "experiments/logs/time_unit.h"

namespace mpcal::experiments {

// The most lines a log may have: 10^7 (28 h at 100 Hz; 10^6 rows are read and
// calibrated in 1.2 s and 172 MB, and both grow linearly), comments and header
// included: what calibrate and apply read, and what simulate-log may write. A longer
// one is refused while it is read, before its rows are parsed.
inline constexpr std::size_t kMaxLogLines = 10'000'000;

// What a log's text may be (estimators/base/text_file.h): kMaxLogLines lines of at
// most 64 KiB, 2 GiB in all (200 bytes a line at the most lines), no NUL byte. An
// interval list is held to the same.
inline constexpr TextLimits kLogTextLimits{
    .max_bytes = std::uintmax_t{1} << 31,
    .max_lines = kMaxLogLines,
    .max_line_bytes = std::size_t{1} << 16,
    .lines_advice = " (28 h at 100 Hz): split it, or decimate it"};

// The text of a log file, read under kLogTextLimits. Throws ConfigError naming the
// file: it cannot be read, is binary (a NUL byte) or beyond a limit.
std::string ReadLogText(const std::filesystem::path& path);

// How the rows get their times: from the time column in `unit` (given; else the
// header's, else detected: time_unit.h), or, with `sample_rate_hz`, from a sample
// index or the row number (sample_index.h). Not both.
struct LogTiming {
  std::optional<TimeUnit> unit;
  std::optional<double> sample_rate_hz;
};

// The time column of a spec that names none (a log read at a sample rate).
inline constexpr int kNoTimeColumn = -1;

// A column spec resolved to column indices.
struct LogColumns {
  int time = 0;  // kNoTimeColumn: none
  std::array<int, 3> axes{1, 2, 3};
};

// A log's header: the column names and, beside each, its unit ("" when none given).
struct LogHeader {
  std::vector<std::string> names;  // empty without a header line
  std::vector<std::string> units;  // one per name
  bool in_comment = false;         // written as a comment (EuRoC, Kalibr)
  int line = 0;                    // the file line of the header (0: none)
  std::size_t width = 0;           // the fields of a row
};

struct RecordedLog {
  std::string path;  // as given (the `source` of ParseRecordedLog)
  std::uintmax_t bytes = 0;
  std::string sha256;                    // of the whole file, 64 lowercase hex digits
  std::vector<std::string> header;       // empty without a header line
  std::vector<std::string> units;        // the header's unit of each column ("" none)
  bool header_in_comment = false;        // the header is a comment line
  char separator = ',';                  // ',' (or blanks) or ';'
  LogTimeUnit time_unit;                 // of the time column as written
  std::optional<double> sample_rate_hz;  // the rate the times were made from [Hz]
  std::vector<LogColumns> columns;       // one per column spec, resolved
  std::vector<double> t;                 // [s] (converted), strictly increasing
  std::vector<std::vector<Eigen::Vector3d>> series;  // one per column spec, as written
  std::vector<int> line;  // the file line of each row, for messages
};

// Reads the whole file and parses it (ParseRecordedLog). No specs: one, the default.
// Throws ConfigError: the file cannot be read, or ParseRecordedLog's errors.
RecordedLog ReadRecordedLog(const std::filesystem::path& path,
                            const std::vector<std::string>& column_specs,
                            const LogTiming& timing = {});

// The same from memory; `source` names the text in messages and in `path`. Throws
// ConfigError "<source>: ..." for text beyond kLogTextLimits or with a NUL byte, and
// "<source>:<line>: <reason>" (the file's own line number) naming the column and the
// offending text: no data rows; a first line of one field with a ';' in it (another
// separator); a row with
// another number of fields than the first; a bad column spec ("column spec '...': ...",
// on the line that sets the columns: the header, or the first row: not 4 entries, an
// entry empty, neither an index nor a name, an index out of range, a name not in the
// header, there twice or without a header, a column named twice; specs with other
// time columns, or sharing an axis, naming both); a selected field
// that is not a decimal number, not finite or out of range; time that goes backwards;
// a duplicate timestamp; a ',' in a ';' file (a decimal comma) or a ';' in another;
// a time unit that is not one (a header's unit of the time column) or a median period
// that is no plausible rate in it (time_unit.h). The time unit: `timing.unit` (given),
// the header's, or detected. With a sample rate: a sample index that is no integer,
// skips or repeats (naming the line, the two indices and --sample-rate-hz), a time
// unit given too, or a time column the header gives a unit of time. Without one: a
// time column named as a sample index, unless its unit is given or declared (naming
// --sample-rate-hz).
RecordedLog ParseRecordedLog(std::string_view text, const std::string& source,
                             const std::vector<std::string>& column_specs,
                             const LogTiming& timing = {});

// The header of a log's text alone (its first lines), to choose columns by name or
// unit before the rows are read: empty names when it has none. Throws what
// ParseRecordedLog throws for those lines.
LogHeader ParseLogHeader(std::string_view text, const std::string& source);

}  // namespace mpcal::experiments
