// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/log_alignment.h"

#include <algorithm>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/base/number_text.h"

namespace mpcal::experiments {
namespace {

double MedianStep(const std::vector<double>& t) {
  std::vector<double> dt(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) dt[k - 1] = t[k] - t[k - 1];
  const auto middle = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), middle, dt.end());
  return *middle;
}

std::string Span(const RecordedLog& log) {
  return log.path + " [" + NumberText(log.t.front()) + ", " + NumberText(log.t.back()) +
         "] s";
}

// Keeps the rows of `log` whose index `keep` holds.
void KeepRows(RecordedLog& log, const std::vector<std::size_t>& keep) {
  for (std::size_t i = 0; i < keep.size(); ++i) {
    log.t[i] = log.t[keep[i]];
    log.line[i] = log.line[keep[i]];
    for (auto& series : log.series) series[i] = series[keep[i]];
  }
  log.t.resize(keep.size());
  log.line.resize(keep.size());
  for (auto& series : log.series) series.resize(keep.size());
}

}  // namespace

void AppendInterpolated(RecordedLog& base, const RecordedLog& other) {
  if (base.t.empty() || other.t.size() < 2) {
    throw ConfigError(other.path + ": needs 2 rows at least to interpolate onto " +
                      base.path);
  }
  const double max_step = kMaxBridgedPeriods * MedianStep(other.t);
  std::vector<std::size_t> keep;
  std::vector<std::vector<Eigen::Vector3d>> added(other.series.size());
  std::size_t k = 0;  // other.t[k] <= t < other.t[k + 1]
  for (std::size_t i = 0; i < base.t.size(); ++i) {
    const double t = base.t[i];
    if (t < other.t.front() || t > other.t.back()) continue;
    while (k + 2 < other.t.size() && other.t[k + 1] <= t) ++k;
    const double h = other.t[k + 1] - other.t[k];
    if (h > max_step && t > other.t[k]) {
      throw ConfigError(
          base.path + ":" + std::to_string(base.line[i]) + ": its time " + NumberText(t) +
          " s falls in a step of " + NumberText(h) + " s of " + other.path + " (lines " +
          std::to_string(other.line[k]) + " to " + std::to_string(other.line[k + 1]) +
          "), more than " + NumberText(kMaxBridgedPeriods) +
          " of its median periods: a pause interpolation cannot bridge");
    }
    const double l = (t - other.t[k]) / h;
    for (std::size_t s = 0; s < other.series.size(); ++s) {
      const std::vector<Eigen::Vector3d>& y = other.series[s];
      added[s].push_back(y[k] + l * (y[k + 1] - y[k]));  // (L)
    }
    keep.push_back(i);
  }
  if (keep.size() < 2) {
    throw ConfigError("the logs " + Span(base) + " and " + Span(other) +
                      " share fewer than 2 rows of time: are they of one recording, "
                      "with times on one clock and in one unit?");
  }
  KeepRows(base, keep);
  for (std::size_t s = 0; s < other.series.size(); ++s) {
    base.columns.push_back(other.columns[s]);
    base.series.push_back(std::move(added[s]));
  }
}

}  // namespace mpcal::experiments
