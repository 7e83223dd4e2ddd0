// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/sample_index.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"
#include "experiments/logs/log_text.h"
#include "experiments/logs/time_unit.h"

namespace mpcal::experiments {
namespace {

// 2^53: every integer up to it is a double, and n + 1 is exact.
constexpr double kMaxIndex = 9007199254740992.0;

constexpr std::array<std::string_view, 11> kIndexNames = {
    "n",         "n_samples",     "n_sample", "sample", "samples", "sample_index",
    "sample_nr", "sample_number", "index",    "idx",    "counter"};

// "column 2 (n_samples)".
std::string ColumnName(int column, const RecordedLog& log) {
  std::string name = "column " + std::to_string(column);
  if (!log.header.empty())
    name += " (" + log.header[static_cast<std::size_t>(column)] + ")";
  return name;
}

bool IsIndexValue(double value) {
  return value == std::floor(value) && std::abs(value) <= kMaxIndex;
}

}  // namespace

double CheckedSampleRate(double rate_hz) {
  if (!(rate_hz >= kMinRateHz && rate_hz <= kMaxRateHz)) {
    throw ConfigError("--sample-rate-hz " + NumberText(rate_hz) + ": must be within " +
                      NumberText(kMinRateHz) + " to " + NumberText(kMaxRateHz) + " Hz");
  }
  return rate_hz;
}

bool IsSampleIndexName(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(kIndexNames.begin(), kIndexNames.end(), lower) != kIndexNames.end();
}

std::string SampleIndexProblem(double value, std::string_view text,
                               std::optional<double> previous, int previous_line) {
  if (!IsIndexValue(value)) {
    return log_text::Quoted(text) +
           " is not a sample index (an integer up to 2^53): --sample-rate-hz reads "
           "this column as one; a log with times needs no --sample-rate-hz";
  }
  if (!previous || value == *previous + 1.0) return "";
  const std::string after =
      " after " + NumberText(*previous) + " (line " + std::to_string(previous_line) + ")";
  const std::string rule =
      ": --sample-rate-hz needs every sample, each index 1 more than the one before "
      "(a log with dropped samples needs its times)";
  if (value > *previous) {
    const double missing = value - *previous - 1.0;
    return "sample index " + NumberText(value) + after + ": a gap, " +
           NumberText(missing) + (missing == 1.0 ? " sample" : " samples") + " missing" +
           rule;
  }
  return "sample index " + NumberText(value) + after +
         (value == *previous ? ": a repeat" : ": goes back") + rule;
}

void CheckLogTiming(const RecordedLog& log, const LogTiming& timing,
                    const std::string& source, int line) {
  const int column = log.columns.front().time;
  const bool has_name = column != kNoTimeColumn && !log.header.empty();
  const std::string unit = has_name ? log.units[static_cast<std::size_t>(column)] : "";
  if (timing.sample_rate_hz) {
    CheckedSampleRate(*timing.sample_rate_hz);
    if (timing.unit) {
      throw ConfigError(
          "--sample-rate-hz and --time-unit: the one reads the rows as samples at a "
          "rate, the other the first column as times; give one of them");
    }
    if (!TimeUnitNamed(unit)) return;
    log_text::Fail(
        source, line,
        "the " + ColumnName(column, log) + " is a time (its unit " +
            log_text::Quoted(unit) +
            " in the header), and --sample-rate-hz is for a log whose first column "
            "is a sample index, or that has none: leave --sample-rate-hz out, or "
            "name the columns without the time (--columns ax,ay,az)");
  }
  if (timing.unit || !has_name || !unit.empty() ||
      !IsSampleIndexName(log.header[static_cast<std::size_t>(column)])) {
    return;
  }
  log_text::Fail(
      source, line,
      "the " + ColumnName(column, log) +
          " is named as a sample index, not a time: give the log's rate, "
          "--sample-rate-hz R (times n / R), or --time-unit if it holds times");
}

}  // namespace mpcal::experiments
