// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/user_intervals.h"

#include <algorithm>
#include <optional>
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

constexpr std::string_view kHandColumns[] = {"t_start_s", "t_end_s"};

// Where a row's fields are: the two of the hand-written form, or calibrate's
// intervals.csv's start_s, end_s and used among its columns.
struct Layout {
  std::size_t start = 0;
  std::size_t end = 1;
  std::optional<std::size_t> used;  // calibrate's form only
  std::size_t fields = 2;           // hand: exactly; calibrate's: at least (up to used)
  std::string_view start_name = kHandColumns[0];
  std::string_view end_name = kHandColumns[1];
};

// (It appends: an operator+ chain from a literal trips GCC 12's -Wrestrict.)
std::string Range(const UserInterval& u) {
  std::string text = "[";
  text.append(NumberText(u.start_s)).append(", ").append(NumberText(u.end_s));
  return text.append("] s");
}

bool IsHeader(const std::vector<std::string_view>& fields) {
  return std::all_of(fields.begin(), fields.end(), log_text::IsName);
}

std::optional<std::size_t> IndexOf(const std::vector<std::string_view>& fields,
                                   std::string_view name) {
  const auto it = std::find(fields.begin(), fields.end(), name);
  if (it == fields.end()) return std::nullopt;
  return static_cast<std::size_t>(it - fields.begin());
}

Layout LayoutOf(const DataLine& header, const std::vector<std::string_view>& fields,
                const std::string& source) {
  if (fields.size() == 2 && fields[0] == kHandColumns[0] &&
      fields[1] == kHandColumns[1]) {
    return {};
  }
  const auto start = IndexOf(fields, "start_s"), end = IndexOf(fields, "end_s");
  const auto used = IndexOf(fields, "used");
  if (!start || !end || !used) {
    Fail(source, header.number,
         "the header must be t_start_s,t_end_s (or that of calibrate's intervals.csv, "
         "with the columns start_s, end_s and used), not " +
             Quoted(header.text));
  }
  return {.start = *start,
          .end = *end,
          .used = used,
          .fields = std::max({*start, *end, *used}) + 1,
          .start_name = "start_s",
          .end_name = "end_s"};
}

void CheckFieldCount(const DataLine& row, std::size_t count, const Layout& layout,
                     const std::string& source) {
  if (!layout.used && count != 2) {
    Fail(source, row.number,
         "expected 2 fields (t_start_s,t_end_s), got " + std::to_string(count) + ": " +
             Quoted(row.text));
  }
  if (layout.used && count < layout.fields) {
    Fail(source, row.number,
         "expected at least " + std::to_string(layout.fields) +
             " fields (the header's up to used), got " + std::to_string(count) + ": " +
             Quoted(row.text));
  }
}

// calibrate's form: whether the row's interval was used.
bool Used(const DataLine& row, std::string_view field, const std::string& source) {
  if (field == "true") return true;
  if (field != "false") {
    Fail(source, row.number, "used: " + Quoted(field) + " must be true or false");
  }
  return false;
}

// The row's interval; none for a row of calibrate's form that was not used.
std::optional<UserInterval> ParseRow(const DataLine& row,
                                     const std::vector<std::string_view>& fields,
                                     const Layout& layout, const std::string& source) {
  CheckFieldCount(row, fields.size(), layout, source);
  if (layout.used && !Used(row, fields[*layout.used], source)) return std::nullopt;
  UserInterval u;
  u.line = row.number;
  const std::pair<std::size_t, std::string_view> columns[] = {
      {layout.start, layout.start_name}, {layout.end, layout.end_name}};
  double* values[] = {&u.start_s, &u.end_s};
  for (int k = 0; k < 2; ++k) {
    const std::string_view text = fields[columns[k].first];
    const DecimalNumber n = ParseDecimal(text);
    if (!n.value) {
      Fail(source, row.number,
           std::string(columns[k].second) + ": " + Quoted(text) + " " + n.problem);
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
  Layout layout;
  bool first = true;
  while (lines.Next(row, source)) {
    log_text::SplitFields(row.text, fields);
    if (first) log_text::CheckSeparator(row, fields, source);
    if (std::exchange(first, false) && IsHeader(fields)) {
      layout = LayoutOf(row, fields, source);
      continue;
    }
    const std::optional<UserInterval> u = ParseRow(row, fields, layout, source);
    if (!u) continue;
    intervals.push_back(*u);
    if (intervals.size() > 1) CheckOrder(intervals.end()[-2], intervals.back(), source);
  }
  if (intervals.empty()) {
    Fail(source, std::max(lines.last_line(), 1),
         layout.used ? "the file has no used intervals (used = true)"
                     : "the file has no intervals");
  }
  return intervals;
}

UserIntervalFile ReadUserIntervals(const std::filesystem::path& path) {
  return {.source = path.string(),
          .intervals = ParseUserIntervals(
              ReadTextFile(path, "list of intervals", kLogTextLimits), path.string())};
}

std::vector<LogInterval> UserIntervalRecords(const UserIntervalFile& file,
                                             std::span<const double> t,
                                             std::span<const Eigen::Vector3d> samples,
                                             const std::string& log_source) {
  std::vector<LogInterval> records;
  for (const UserInterval& u : file.intervals) {
    if (t.empty() || u.start_s < t.front() || u.end_s > t.back()) {
      Fail(file.source, u.line,
           "the interval " + Range(u) + " is not within the time of the log " +
               log_source +
               (t.empty() ? std::string(" (no samples)")
                          : " [" + NumberText(t.front()) + ", " + NumberText(t.back()) +
                                "] s"));
    }
    const auto begin = static_cast<std::size_t>(
        std::lower_bound(t.begin(), t.end(), u.start_s) - t.begin());
    const auto end = static_cast<std::size_t>(
        std::upper_bound(t.begin(), t.end(), u.end_s) - t.begin());
    if (end < begin + 2) {
      Fail(file.source, u.line,
           "the interval " + Range(u) + " holds " + std::to_string(end - begin) +
               (end - begin == 1 ? " sample" : " samples") + " of the log " + log_source +
               ", fewer than 2");
    }
    records.push_back(IntervalOf(t, samples, begin, end));
  }
  return records;
}

}  // namespace mpcal::experiments
