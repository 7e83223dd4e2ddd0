// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/recorded_log.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstring>
#include <system_error>

#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/digest.h"
#include "estimators/base/number_text.h"
#include "experiments/logs/log_text.h"
#include "experiments/logs/sample_index.h"

namespace mpcal::experiments {
namespace {

using log_text::DataLine;
using log_text::Fail;
using log_text::Quoted;

// The first four columns: time and x, y, z. An empty spec means this, or, at a
// sample rate for rows of three fields, the three axes without a time.
constexpr char kDefaultColumnSpec[] = "0,1,2,3";
constexpr char kDefaultAxesSpec[] = "0,1,2";

std::string ColumnName(int column, const std::vector<std::string>& header) {
  std::string name = "column " + std::to_string(column);
  if (!header.empty()) name += " (" + header[column] + ")";
  return name;
}

// "t, x, y, z", cut after about 200 characters.
std::string NameList(const std::vector<std::string>& header) {
  constexpr std::size_t kLength = 200;
  std::string list;
  for (const std::string& name : header) {
    if (list.size() > kLength) return list + ", ...";
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

// The column an entry of a spec names; "" when it names one, else what is wrong.
std::string ResolveEntry(std::string_view entry, const std::vector<std::string>& header,
                         int columns, int& column) {
  if (entry.empty()) return "an entry is empty";
  if (std::all_of(entry.begin(), entry.end(),
                  [](char c) { return c >= '0' && c <= '9'; })) {
    const auto [end, error] =
        std::from_chars(entry.data(), entry.data() + entry.size(), column);
    if (error != std::errc() || column >= columns) {
      return "column " + Quoted(entry) + " is out of range: the file has " +
             std::to_string(columns) + " columns (0 to " + std::to_string(columns - 1) +
             ")";
    }
    return "";
  }
  if (!log_text::IsName(entry)) {
    return Quoted(entry) + " is neither a column index (0, 1, ...) nor a header name";
  }
  if (header.empty()) {
    return Quoted(entry) + " is a name, but the file has no header line: use indices";
  }
  const auto found = std::find(header.begin(), header.end(), entry);
  if (found == header.end()) {
    return "no column " + Quoted(entry) + " in the header (" + NameList(header) + ")";
  }
  if (std::find(found + 1, header.end(), entry) != header.end()) {
    return "the header names " + Quoted(entry) + " more than once";
  }
  column = static_cast<int>(found - header.begin());
  return "";
}

// Resolves `spec` (empty: kDefaultColumnSpec, or kDefaultAxesSpec at a sample rate for
// rows of three fields) against a file of `columns` fields per row and its `header`
// (empty without a header line). Three entries, the axes without a time, at a sample
// rate (`by_rate`). Throws ConfigError
// "<source>:<line>: column spec '...': ..." (the line that sets the columns: the
// header, or the first row) when the spec does not have 4 entries, an entry is empty,
// neither an index nor a name, an index is out of range, a name is not in the header
// (or is there twice, or there is no header), or a column is named twice.
LogColumns ParseColumnSpec(std::string_view spec, const std::vector<std::string>& header,
                           int columns, bool by_rate, const std::string& source,
                           int line) {
  if (spec.empty())
    spec = by_rate && columns == 3 ? kDefaultAxesSpec : kDefaultColumnSpec;
  const auto fail = [&](const std::string& reason) {
    Fail(source, line, "column spec " + Quoted(spec) + ": " + reason);
  };
  std::vector<std::string_view> entries;
  log_text::SplitFields(spec, entries);
  const std::size_t wanted = by_rate && entries.size() == 3 ? 3 : 4;
  if (entries.size() != wanted) {
    fail("needs 4 entries, the time column and three axes (e.g. 0,1,2,3 or " +
         std::string("t,ax,ay,az; with --sample-rate-hz, or the three axes alone), "
                     "got ") +
         std::to_string(entries.size()));
  }
  std::array<int, 4> picked{kNoTimeColumn};
  const std::size_t first = 4 - wanted;  // 1 without a time column
  for (std::size_t k = first; k < 4; ++k) {
    const std::string problem =
        ResolveEntry(entries[k - first], header, columns, picked[k]);
    if (!problem.empty()) fail(problem);
    if (std::find(picked.begin(), picked.begin() + k, picked[k]) != picked.begin() + k) {
      fail(ColumnName(picked[k], header) + " is named twice");
    }
  }
  return LogColumns{picked[0], {picked[1], picked[2], picked[3]}};
}

// Reads the rows after the column layout is known, into `log`.
class RowReader {
 public:
  RowReader(RecordedLog& log, const std::string& source, int layout_line,
            std::size_t width, bool by_rate)
      : log_(log),
        source_(source),
        layout_line_(layout_line),
        width_(width),
        by_rate_(by_rate) {}

  void Read(const DataLine& row, const std::vector<std::string_view>& fields) {
    if (fields.size() != width_) {
      Fail(source_, row.number,
           "expected " + std::to_string(width_) + " fields (as " +
               (log_.header.empty() ? "on" : "the header on") + " line " +
               std::to_string(layout_line_) + "), got " + std::to_string(fields.size()) +
               ": " + Quoted(row.text));
    }
    const int time_column = log_.columns.front().time;
    double t = static_cast<double>(log_.t.size());  // the row, without a time column
    if (time_column != kNoTimeColumn) {
      t = Number(row, fields, time_column);
      if (by_rate_) {
        CheckIndex(row, fields[time_column], t);
      } else if (!log_.t.empty()) {
        CheckTime(row, fields[time_column], t);
      }
    }
    for (std::size_t s = 0; s < log_.columns.size(); ++s) {
      const std::array<int, 3>& axes = log_.columns[s].axes;
      Eigen::Vector3d reading;  // x, y, z in turn: the first bad field is the one named
      for (int a = 0; a < 3; ++a) reading[a] = Number(row, fields, axes[a]);
      log_.series[s].push_back(reading);
    }
    log_.t.push_back(t);
    log_.line.push_back(row.number);
  }

 private:
  double Number(const DataLine& row, const std::vector<std::string_view>& fields,
                int column) const {
    const DecimalNumber n = ParseDecimal(fields[column]);
    if (!n.value) {
      Fail(source_, row.number,
           ColumnName(column, log_.header) + ": " + Quoted(fields[column]) + " " +
               n.problem);
    }
    return *n.value;
  }

  void CheckTime(const DataLine& row, std::string_view text, double t) const {
    const double previous = log_.t.back();
    if (t > previous) return;
    const std::string column = ColumnName(log_.columns.front().time, log_.header);
    const std::string before = " (line " + std::to_string(log_.line.back());
    if (t == previous) {
      Fail(source_, row.number,
           column + ": duplicate timestamp " + Quoted(text) + before +
               " has the same time)");
    }
    Fail(source_, row.number,
         column + ": time " + Quoted(text) + " goes backwards" + before + " has " +
             NumberText(previous) + ")");
  }

  void CheckIndex(const DataLine& row, std::string_view text, double n) const {
    const std::string problem = SampleIndexProblem(
        n, text, log_.t.empty() ? std::nullopt : std::optional<double>(log_.t.back()),
        log_.line.empty() ? 0 : log_.line.back());
    if (problem.empty()) return;
    Fail(source_, row.number,
         ColumnName(log_.columns.front().time, log_.header) + ": " + problem);
  }

  RecordedLog& log_;
  const std::string& source_;
  int layout_line_;
  std::size_t width_;
  bool by_rate_;  // the time column a sample index
};

// Several sensors read their own columns: an axis of one spec in another (an IMU's
// accelerometer columns given as its gyroscope's) is refused, naming both specs.
void CheckSeparateAxes(const std::vector<LogColumns>& resolved,
                       const std::vector<std::string>& specs,
                       const std::vector<std::string>& header, const std::string& source,
                       int line) {
  for (std::size_t a = 0; a < resolved.size(); ++a) {
    for (std::size_t b = a + 1; b < resolved.size(); ++b) {
      for (const int x : resolved[a].axes) {
        if (std::find(resolved[b].axes.begin(), resolved[b].axes.end(), x) ==
            resolved[b].axes.end()) {
          continue;
        }
        const std::string name = static_cast<std::size_t>(x) < header.size()
                                     ? " (" + header[static_cast<std::size_t>(x)] + ")"
                                     : "";
        Fail(source, line,
             "column spec " + std::to_string(a + 1) + " " + Quoted(specs[a]) +
                 " and column spec " + std::to_string(b + 1) + " " + Quoted(specs[b]) +
                 " share column " + std::to_string(x) + name +
                 ": each sensor reads its own three columns");
      }
    }
  }
}

std::vector<LogColumns> ResolveSpecs(const std::vector<std::string>& specs,
                                     const std::vector<std::string>& header,
                                     std::size_t width, bool by_rate,
                                     const std::string& source, int line) {
  const int columns = static_cast<int>(std::min<std::size_t>(width, INT_MAX));
  std::vector<LogColumns> resolved;
  for (const std::string& spec : specs) {
    resolved.push_back(ParseColumnSpec(spec, header, columns, by_rate, source, line));
  }
  if (resolved.empty())
    resolved.push_back(ParseColumnSpec("", header, columns, by_rate, source, line));
  for (const LogColumns& c : resolved) {
    if (c.time != resolved.front().time) {
      Fail(source, line,
           "the column specs name different time columns (" +
               std::to_string(resolved.front().time) + " and " + std::to_string(c.time) +
               "): one log has one time");
    }
  }
  CheckSeparateAxes(resolved, specs, header, source, line);
  return resolved;
}

// The number of '\n' in the text, by memchr (a bound on the rows, to reserve for).
std::size_t LineEnds(std::string_view text) {
  std::size_t count = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const void* end = std::memchr(text.data() + at, '\n', text.size() - at);
    if (end == nullptr) break;
    at = static_cast<std::size_t>(static_cast<const char*>(end) - text.data()) + 1;
    ++count;
  }
  return count;
}

bool IsHeader(const std::vector<std::string_view>& fields) {
  log_text::HeaderField parsed;
  return std::all_of(fields.begin(), fields.end(), [&](std::string_view f) {
    return log_text::ParseHeaderField(f, parsed);
  });
}

void AssignHeader(const std::vector<std::string_view>& fields, int line, bool in_comment,
                  LogHeader& header) {
  log_text::HeaderField parsed;
  for (const std::string_view f : fields) {
    log_text::ParseHeaderField(f, parsed);
    header.names.emplace_back(parsed.name);
    header.units.emplace_back(parsed.unit);
  }
  header.in_comment = in_comment;
  header.line = line;
}

// A comment just before the first row that is its header (EuRoC, Kalibr): as many
// header fields as the row, one at least with a unit (a comment of plain words is
// a comment).
bool IsCommentHeader(const DataLine& comment, char separator, std::size_t width,
                     std::vector<std::string_view>& fields) {
  if (comment.text.empty()) return false;
  log_text::SplitFields(comment.text, fields, separator);
  log_text::HeaderField parsed;
  return fields.size() == width && IsHeader(fields) &&
         std::any_of(fields.begin(), fields.end(), [&](std::string_view f) {
           return log_text::ParseHeaderField(f, parsed) && !parsed.unit.empty();
         });
}

// The lines that set a log's layout: its separator, its header (a line, a comment
// or none) and the number of fields of a row, with `row` and `fields` left at the
// first data row.
struct Layout {
  char separator = ',';
  LogHeader header;
  int line = 0;  // the line that sets the number of fields
  std::size_t width = 0;
};

Layout ReadLayout(log_text::LineReader& lines, const std::string& source, DataLine& row,
                  std::vector<std::string_view>& fields) {
  if (!lines.Next(row, source)) {
    Fail(source, std::max(lines.last_line(), 1), "the log has no data rows");
  }
  Layout layout;
  layout.separator = log_text::SeparatorOf(row);
  log_text::CheckSeparatorUse(row, layout.separator, source);
  log_text::SplitFields(row.text, fields, layout.separator);
  layout.line = row.number;
  layout.width = fields.size();
  layout.header.width = fields.size();
  log_text::CheckSeparator(row, fields, source);
  if (IsHeader(fields)) {
    AssignHeader(fields, row.number, false, layout.header);
    if (!lines.Next(row, source)) {
      Fail(source, layout.line, "the log has a header line but no data rows");
    }
    log_text::CheckSeparatorUse(row, layout.separator, source);
    log_text::SplitFields(row.text, fields, layout.separator);
    return layout;
  }
  const DataLine comment = lines.comment_before();
  std::vector<std::string_view> names;
  if (IsCommentHeader(comment, layout.separator, layout.width, names)) {
    AssignHeader(names, comment.number, true, layout.header);
  }
  return layout;
}

// The median of t[k+1] - t[k] (at least 2 rows).
double MedianPeriod(const std::vector<double>& t) {
  std::vector<double> dt(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) dt[k - 1] = t[k] - t[k - 1];
  const auto middle = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), middle, dt.end());
  return *middle;
}

// The time unit given, or the header's of the time column; ConfigError naming the
// column when its unit is none of time.
std::optional<LogTimeUnit> DeclaredTimeUnit(const RecordedLog& log,
                                            std::optional<TimeUnit> given,
                                            const std::string& source, int line) {
  if (given) return LogTimeUnit{.unit = *given, .origin = TimeUnitOrigin::kGiven};
  const auto column = static_cast<std::size_t>(log.columns.front().time);
  if (log.units.empty() || log.units[column].empty()) return std::nullopt;
  if (const std::optional<TimeUnit> unit = TimeUnitNamed(log.units[column])) {
    return LogTimeUnit{.unit = *unit, .origin = TimeUnitOrigin::kHeader};
  }
  Fail(source, line,
       "the time " + ColumnName(static_cast<int>(column), log.header) + " has the unit " +
           Quoted(log.units[column]) +
           " in the header, not one of time (s, ms, us, ns); give --time-unit, or the "
           "columns with --columns");
}

// The times as read, in the log's unit, to seconds; ConfigError when two become one
// (timestamps closer than a double resolves at their size). At a sample rate R: the
// index (or row) over R.
void ConvertTime(RecordedLog& log, const LogTiming& timing, const std::string& source,
                 int layout_line) {
  if (timing.sample_rate_hz) {
    for (double& t : log.t) t /= *timing.sample_rate_hz;
    log.time_unit =
        LogTimeUnit{.unit = TimeUnit::kSeconds, .origin = TimeUnitOrigin::kGiven};
    log.sample_rate_hz = timing.sample_rate_hz;
    return;
  }
  const std::optional<LogTimeUnit> declared =
      DeclaredTimeUnit(log, timing.unit, source, layout_line);
  log.time_unit = declared.value_or(LogTimeUnit{});
  if (log.t.size() >= 2) {
    log.time_unit = ResolveTimeUnit(MedianPeriod(log.t), declared, source);
  }
  const double f = SecondsPerUnit(log.time_unit.unit);
  if (f == 1.0) return;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    log.t[k] *= f;
    if (k > 0 && !(log.t[k] > log.t[k - 1])) {
      Fail(source, log.line[k],
           "its time and that of line " + std::to_string(log.line[k - 1]) +
               " are the same number of seconds (as a double)");
    }
  }
}

// The first row, on the line that set the layout when there is no header: where it
// holds names beside numbers or empty fields, it was meant as a header, and its error
// says why it is not one (a trailing comma, a name with '-' or '.').
void ReadFirstRow(RowReader& reader, const DataLine& row,
                  const std::vector<std::string_view>& fields, bool no_header) {
  try {
    reader.Read(row, fields);
  } catch (const ConfigError& e) {
    const auto field = std::find_if(fields.begin(), fields.end(), [](std::string_view f) {
      return !log_text::IsName(f);
    });
    if (!no_header || field == fields.end() ||
        std::none_of(fields.begin(), fields.end(), log_text::IsName)) {
      throw;
    }
    throw ConfigError(std::string(e.what()) + "; if line " + std::to_string(row.number) +
                      " is a header, every field must be a name [A-Za-z_][A-Za-z0-9_]*: "
                      "field " +
                      std::to_string(field - fields.begin()) + " " +
                      (field->empty() ? "is empty (a trailing or doubled comma?)"
                                      : log_text::Quoted(*field) + " is not"));
  }
}

}  // namespace

RecordedLog ParseRecordedLog(std::string_view text, const std::string& source,
                             const std::vector<std::string>& column_specs,
                             const LogTiming& timing) {
  CheckText(text, kLogTextLimits, source, "log");
  RecordedLog log;
  log.path = source;
  log.bytes = text.size();
  const std::size_t rows = LineEnds(text);
  log.sha256 = Sha256Hex(text);
  log_text::LineReader lines(text);
  DataLine row;
  std::vector<std::string_view> fields;
  Layout layout = ReadLayout(lines, source, row, fields);
  log.header = std::move(layout.header.names);
  log.units = std::move(layout.header.units);
  log.header_in_comment = layout.header.in_comment;
  log.separator = layout.separator;
  const int columns_line = layout.header.line ? layout.header.line : layout.line;
  const bool by_rate = timing.sample_rate_hz.has_value();
  log.columns =
      ResolveSpecs(column_specs, log.header, layout.width, by_rate, source, columns_line);
  CheckLogTiming(log, timing, source, columns_line);
  log.t.reserve(rows + 1);
  log.line.reserve(rows + 1);
  log.series.assign(log.columns.size(), {});
  for (auto& series : log.series) series.reserve(rows + 1);
  RowReader reader(log, source, columns_line, layout.width, by_rate);
  ReadFirstRow(reader, row, fields, log.header.empty());
  while (lines.Next(row, source)) {
    log_text::CheckSeparatorUse(row, log.separator, source);
    log_text::SplitFields(row.text, fields, log.separator);
    reader.Read(row, fields);
  }
  ConvertTime(log, timing, source, columns_line);
  return log;
}

LogHeader ParseLogHeader(std::string_view text, const std::string& source) {
  CheckText(text, kLogTextLimits, source, "log");
  log_text::LineReader lines(text);
  DataLine row;
  std::vector<std::string_view> fields;
  return ReadLayout(lines, source, row, fields).header;
}

RecordedLog ReadRecordedLog(const std::filesystem::path& path,
                            const std::vector<std::string>& column_specs,
                            const LogTiming& timing) {
  return ParseRecordedLog(ReadLogText(path), path.string(), column_specs, timing);
}

std::string ReadLogText(const std::filesystem::path& path) {
  return ReadTextFile(path, "log", kLogTextLimits);
}

}  // namespace mpcal::experiments
