#include "experiments/logs/user_intervals.h"

#include <algorithm>
#include <utility>

#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/number_text.h"
#include "estimators/base/text_file.h"
#include "experiments/logs/log_text.h"
#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {
namespace {

using log_text::DataLine;
using log_text::Fail;
using log_text::Quoted;

constexpr const char* kColumnNames[] = {"t_start_s", "t_end_s"};

// (It appends: an operator+ chain from a literal trips GCC 12's -Wrestrict.)
std::string Range(const UserInterval& u) {
  std::string text = "[";
  text.append(NumberText(u.start_s)).append(", ").append(NumberText(u.end_s));
  return text.append("] s");
}

bool IsHeader(const std::vector<std::string_view>& fields) {
  return std::all_of(fields.begin(), fields.end(), log_text::IsName);
}

UserInterval ParseRow(const DataLine& row, const std::vector<std::string_view>& fields,
                      const std::string& source) {
  if (fields.size() != 2) {
    Fail(source, row.number,
         "expected 2 fields (t_start_s,t_end_s), got " + std::to_string(fields.size()) +
             ": " + Quoted(row.text));
  }
  UserInterval u;
  u.line = row.number;
  double* values[] = {&u.start_s, &u.end_s};
  for (int k = 0; k < 2; ++k) {
    const DecimalNumber n = ParseDecimal(fields[k]);
    if (!n.value) {
      Fail(source, row.number,
           std::string(kColumnNames[k]) + ": " + Quoted(fields[k]) + " " + n.problem);
    }
    *values[k] = *n.value;
  }
  if (!(u.start_s < u.end_s)) {
    Fail(source, row.number, "the interval " + Range(u) + " must start before it ends");
  }
  return u;
}

void CheckOrder(const UserInterval& previous, const UserInterval& u,
                const std::string& source) {
  const std::string above = " (line " + std::to_string(previous.line) + ")";
  if (u.start_s < previous.start_s) {
    Fail(source, u.line,
         "the interval " + Range(u) + " is out of order: it starts before " +
             Range(previous) + above);
  }
  if (u.start_s <= previous.end_s) {
    Fail(source, u.line,
         "the interval " + Range(u) + " overlaps " + Range(previous) + above);
  }
}

}  // namespace

std::vector<UserInterval> ParseUserIntervals(std::string_view text,
                                             const std::string& source) {
  CheckText(text, kLogTextLimits, source, "list of intervals");
  log_text::LineReader lines(text);
  DataLine row;
  std::vector<std::string_view> fields;
  std::vector<UserInterval> intervals;
  bool first = true;
  while (lines.Next(row, source)) {
    log_text::SplitFields(row.text, fields);
    if (first) log_text::CheckSeparator(row, fields, source);
    if (std::exchange(first, false) && IsHeader(fields)) {
      if (fields.size() != 2 || fields[0] != kColumnNames[0] ||
          fields[1] != kColumnNames[1]) {
        Fail(source, row.number,
             "the header must be t_start_s,t_end_s, not " + Quoted(row.text));
      }
      continue;
    }
    intervals.push_back(ParseRow(row, fields, source));
    if (intervals.size() > 1) CheckOrder(intervals.end()[-2], intervals.back(), source);
  }
  if (intervals.empty()) {
    Fail(source, std::max(lines.last_line(), 1), "the file has no intervals");
  }
  return intervals;
}

std::vector<UserInterval> ReadUserIntervals(const std::filesystem::path& path) {
  return ParseUserIntervals(ReadTextFile(path, "list of intervals", kLogTextLimits),
                            path.string());
}

std::vector<LogInterval> UserIntervalRecords(const std::vector<UserInterval>& intervals,
                                             std::span<const double> t,
                                             std::span<const Eigen::Vector3d> samples,
                                             const std::string& source) {
  std::vector<LogInterval> records;
  for (const UserInterval& u : intervals) {
    if (t.empty() || u.start_s < t.front() || u.end_s > t.back()) {
      Fail(source, u.line,
           "the interval " + Range(u) + " is not within the log's time" +
               (t.empty() ? std::string(" (no samples)")
                          : " [" + NumberText(t.front()) + ", " + NumberText(t.back()) +
                                "] s"));
    }
    const auto begin = static_cast<std::size_t>(
        std::lower_bound(t.begin(), t.end(), u.start_s) - t.begin());
    const auto end = static_cast<std::size_t>(
        std::upper_bound(t.begin(), t.end(), u.end_s) - t.begin());
    if (end < begin + 2) {
      Fail(source, u.line,
           "the interval " + Range(u) + " holds " + std::to_string(end - begin) +
               (end - begin == 1 ? " sample" : " samples") + " of the log, fewer than 2");
    }
    records.push_back(IntervalOf(t, samples, begin, end));
  }
  return records;
}

}  // namespace mpcal::experiments
