// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/glitches.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "estimators/base/number_format.h"

namespace mpcal::experiments {
namespace {

// The median of `values` (the mean of the middle two for an even count); reorders.
double Median(std::vector<double>& values) {
  const std::size_t n = values.size();
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), middle, values.end());
  if (n % 2 == 1) return *middle;
  return 0.5 * (*middle + *std::max_element(values.begin(), middle));
}

// s_a of (G): the robust white noise per sample of axis a, and at least the axis's
// resolution (its smallest step that is not 0), since a quantised axis quieter than
// half a count has most steps 0 (a MAD of 0) and one count is no glitch. `steps` is
// the caller's buffer, reused across axes.
double RobustStepNoise(const std::vector<Eigen::Vector3d>& x, int a,
                       std::vector<double>& steps) {
  steps.clear();
  double resolution = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j + 1 < x.size(); ++j) {
    const double step = x[j + 1][a] - x[j][a];
    steps.push_back(step);
    if (step != 0.0) resolution = std::min(resolution, std::abs(step));
  }
  const double center = Median(steps);
  for (double& s : steps) s = std::abs(s - center);
  const double noise = 1.4826 * Median(steps) / std::sqrt(2.0);
  return std::isfinite(resolution) ? std::max(noise, resolution) : noise;
}

// m of (G) when row i of axis a is a glitch. The median m of the four neighbours lies
// in [lo, hi], their range, and their spread d is at least (hi - lo) / 2, so a row
// within 10 max((hi - lo) / 2, s_a) of both ends passes (G) without the sort: the
// test is exact, and most rows of a log take only this first branch.
std::optional<double> GlitchAt(const std::vector<Eigen::Vector3d>& x, std::size_t i,
                               int a, double noise) {
  std::array<double, 4> n{x[i - 2][a], x[i - 1][a], x[i + 1][a], x[i + 2][a]};
  const auto [lo, hi] = std::minmax_element(n.begin(), n.end());
  const double v = x[i][a];
  const double least_bound = kGlitchRatio * std::max(0.5 * (*hi - *lo), noise);
  if (std::max(std::abs(v - *lo), std::abs(v - *hi)) <= least_bound) return std::nullopt;
  std::sort(n.begin(), n.end());
  const double m = 0.5 * (n[1] + n[2]);
  const double d = std::max(m - n[0], n[3] - m);
  if (std::abs(v - m) > kGlitchRatio * std::max(d, noise)) return m;  // (G)
  return std::nullopt;
}

}  // namespace

std::vector<Glitch> DropGlitches(RecordedLog& log) {
  const std::size_t n = log.t.size();
  std::vector<Glitch> glitches;
  if (n < 5) return glitches;
  std::vector<bool> drop(n, false);
  std::vector<double> steps;
  steps.reserve(n);
  for (std::size_t s = 0; s < log.series.size(); ++s) {
    const std::vector<Eigen::Vector3d>& x = log.series[s];
    for (int a = 0; a < 3; ++a) {
      const double noise = RobustStepNoise(x, a, steps);
      for (std::size_t i = 2; i + 2 < n; ++i) {
        const std::optional<double> m = GlitchAt(x, i, a, noise);
        if (!m || drop[i]) continue;
        drop[i] = true;
        glitches.push_back({.line = log.line[i],
                            .t_s = log.t[i],
                            .series = s,
                            .axis = a,
                            .column = log.columns[s].axes[static_cast<std::size_t>(a)],
                            .value = x[i][a],
                            .neighbours = *m});
      }
    }
  }
  if (glitches.empty()) return glitches;
  std::sort(glitches.begin(), glitches.end(),
            [](const Glitch& a, const Glitch& b) { return a.line < b.line; });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (drop[i]) continue;
    log.t[kept] = log.t[i];
    log.line[kept] = log.line[i];
    for (std::vector<Eigen::Vector3d>& x : log.series) x[kept] = x[i];
    ++kept;
  }
  log.t.resize(kept);
  log.line.resize(kept);
  for (std::vector<Eigen::Vector3d>& x : log.series) x.resize(kept);
  return glitches;
}

std::string GlitchNote(const Glitch& g) {
  return "line " + std::to_string(g.line) + " (t = " + FormatNumber(g.t_s) +
         " s): column " + std::to_string(g.column) + " reads " + FormatNumber(g.value) +
         " where its neighbours read " + FormatNumber(g.neighbours) +
         ": an isolated glitch, the row dropped";
}

}  // namespace mpcal::experiments
