// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/static_intervals.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "estimators/base/config_error.h"
#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"

namespace mpcal::experiments {
namespace {

[[noreturn]] void Reject(const std::string& field, double value,
                         const std::string& rule) {
  throw std::invalid_argument("MovingVarianceDetector: " + field + " = " +
                              NumberText(value) + ": " + rule);
}

void CheckOptions(const IntervalOptions& o) {
  if (!std::isfinite(o.window_s) || o.window_s <= 0.0) {
    Reject("window_s", o.window_s, "must be > 0");
  }
  if (!std::isfinite(o.init_static_s) || o.init_static_s <= 0.0) {
    Reject("init_static_s", o.init_static_s, "must be > 0");
  }
  if (!std::isfinite(o.min_interval_s) || o.min_interval_s < 0.0) {
    Reject("min_interval_s", o.min_interval_s, "must be >= 0");
  }
}

void CheckSeries(std::span<const double> t, std::span<const Eigen::Vector3d> samples) {
  if (t.size() != samples.size()) {
    throw std::invalid_argument("MovingVarianceDetector: t has " +
                                std::to_string(t.size()) + " samples, the series " +
                                std::to_string(samples.size()));
  }
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) {
      Reject("t[" + std::to_string(i) + "]", t[i], "must be finite and increase");
    }
    if (!samples[i].allFinite()) {
      throw std::invalid_argument("MovingVarianceDetector: samples[" + std::to_string(i) +
                                  "] = " + VectorText(samples[i]) + ": must be finite");
    }
  }
}

// The median of t_{i+1} - t_i (the mean of the middle two for an even count).
double MedianPeriod(std::span<const double> t) {
  std::vector<double> d(t.size() - 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d[i] = t[i + 1] - t[i];
  const auto middle = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), middle, d.end());
  if (d.size() % 2 == 1) return *middle;
  return 0.5 * (*middle + *std::max_element(d.begin(), middle));
}

// (V) for every sample from running sums of x - x_0 and (x - x_0)^2. Shifting by x_0
// keeps the sums small; the rounding of a window's difference of sums is then about
// eps n max|x - x_0|^2 [Higham2002, Sec. 3.1], e.g. 1e-16 * 1e6 samples * (3e3
// counts)^2 / 100 = 1e-5 counts^2 per window of 101, against a variance of at least
// the quantization's 1/12.
std::vector<Eigen::Vector3d> MovingVariance(std::span<const Eigen::Vector3d> x,
                                            std::size_t h) {
  const std::size_t n = x.size();
  std::vector<Eigen::Vector3d> s1(n + 1, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> s2(n + 1, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = x[i] - x[0];
    s1[i + 1] = s1[i] + d;
    s2[i + 1] = s2[i] + d.cwiseProduct(d);
  }
  std::vector<Eigen::Vector3d> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= h ? i - h : 0;
    const std::size_t hi = std::min(n, i + h + 1);
    const auto m = static_cast<double>(hi - lo);
    const Eigen::Vector3d sum = s1[hi] - s1[lo];
    const Eigen::Vector3d squares = s2[hi] - s2[lo];
    v[i] = ((squares - sum.cwiseProduct(sum) / m) / (m - 1.0)).cwiseMax(0.0);  // (V)
  }
  return v;
}

// The mean of the first n samples (b0: the init stretch's).
Eigen::Vector3d MeanOfFirst(std::span<const Eigen::Vector3d> x, std::size_t n) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) sum += x[i];
  return sum / static_cast<double>(n);
}

// The median of chi^2_k / k by Wilson-Hilferty, (1 - 2/(9k))^3: within 1e-3 of the
// exact value for k >= 2.
double ChiSquareMedianOverDof(double k) {
  const double c = 1.0 - 2.0 / (9.0 * k);
  return c * c * c;
}

// The median of axis a of v over the windows [lo, hi).
double MedianVariance(const std::vector<Eigen::Vector3d>& v, std::size_t lo,
                      std::size_t hi, int a) {
  std::vector<double> values;
  for (std::size_t i = lo; i < hi; ++i) values.push_back(v[i][a]);
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

LogInterval IntervalOf(std::span<const double> t,
                       std::span<const Eigen::Vector3d> samples, std::size_t begin,
                       std::size_t end) {
  if (!(begin < end && end <= samples.size() && samples.size() == t.size())) {
    throw std::invalid_argument("IntervalOf: samples [" + std::to_string(begin) + ", " +
                                std::to_string(end) + ") of " +
                                std::to_string(samples.size()) +
                                " (t: " + std::to_string(t.size()) + ")");
  }
  LogInterval interval;
  interval.begin = begin;
  interval.end = end;
  interval.start_s = t[begin];
  interval.end_s = t[end - 1];
  interval.samples = end - begin;
  const auto n = static_cast<double>(interval.samples);
  for (std::size_t i = begin; i < end; ++i) interval.mean += samples[i];
  interval.mean /= n;
  Eigen::Vector3d squares = Eigen::Vector3d::Zero();
  for (std::size_t i = begin; i < end; ++i) {
    squares += (samples[i] - interval.mean).cwiseAbs2();
  }
  if (interval.samples > 1) interval.std = (squares / (n - 1.0)).cwiseSqrt();
  return interval;
}

MovingVarianceDetector::MovingVarianceDetector(std::span<const double> t,
                                               std::span<const Eigen::Vector3d> samples,
                                               const IntervalOptions& options,
                                               std::string source)
    : t_(t.begin(), t.end()),
      samples_(samples.begin(), samples.end()),
      options_(options),
      source_(std::move(source)) {
  CheckOptions(options_);
  CheckSeries(t, samples);
  const auto fail = [&](const std::string& reason) {
    throw ConfigError(source_ + ": " + reason);
  };
  if (t_.size() < 2 || t_.back() - t_.front() < options_.init_static_s) {
    fail("the log lasts " + ReadableNumber(t_.size() < 2 ? 0.0 : t_.back() - t_.front()) +
         " s, less than init_static_s " + NumberText(options_.init_static_s) + " s");
  }
  median_period_s_ = MedianPeriod(t_);
  half_window_ = static_cast<std::size_t>(
      std::llround(options_.window_s / (2.0 * median_period_s_)));
  if (half_window_ < 1) {
    fail("window_s " + NumberText(options_.window_s) +
         " s is less than 3 samples at the median period " +
         ReadableNumber(median_period_s_) + " s");
  }
  const double init_end_s = t_.front() + options_.init_static_s;
  init_samples_ = static_cast<std::size_t>(
      std::lower_bound(t_.begin(), t_.end(), init_end_s) - t_.begin());
  if (init_samples_ < 2 * half_window_ + 1) {
    fail("the first init_static_s " + NumberText(options_.init_static_s) + " s hold " +
         std::to_string(init_samples_) + " samples, less than one window of " +
         std::to_string(2 * half_window_ + 1));
  }
  ComputeMotionRatio();
}

void MovingVarianceDetector::CheckInitialStretch(const std::vector<Eigen::Vector3d>& v) {
  const std::size_t h = half_window_;
  initial_stretch_.requested_s = options_.init_static_s;
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    reference[a] = MedianVariance(v, h, init_samples_ - h, a) /
                   ChiSquareMedianOverDof(static_cast<double>(2 * h));
  }
  std::size_t motion = init_samples_;
  for (std::size_t i = 0; i + h < init_samples_ && motion == init_samples_; ++i) {
    for (int a = 0; a < 3; ++a) {
      if (reference[a] > 0.0 && v[i][a] > kInitialMotionRatio * reference[a]) motion = i;
    }
  }
  if (motion < init_samples_) {
    const std::size_t rest = motion > h ? motion - h : 0;
    const std::size_t needed = kMinInitialWindows * (2 * h + 1);
    initial_stretch_.motion_at_s = t_[motion] - t_.front();
    if (rest < needed) {
      throw ConfigError(
          source_ + ": --init-static-s " + NumberText(options_.init_static_s) +
          " s: the log moves " + ReadableNumber(*initial_stretch_.motion_at_s) +
          " s after its start (a moving variance over " +
          NumberText(kInitialMotionRatio) +
          " times the noise of its first seconds), leaving " +
          ReadableNumber(rest > 0 ? t_[rest - 1] - t_.front() : 0.0) +
          " s of rest, less than the " + std::to_string(kMinInitialWindows) +
          " windows (" + std::to_string(needed) +
          " samples) the noise reference needs: record a longer rest at the start");
    }
    init_samples_ = rest;
  }
  initial_stretch_.static_s = t_[init_samples_ - 1] - t_.front();
}

void MovingVarianceDetector::ComputeMotionRatio() {
  const std::vector<Eigen::Vector3d> v = MovingVariance(samples_, half_window_);
  const std::size_t h = half_window_;
  CheckInitialStretch(v);
  for (std::size_t i = h; i + h < init_samples_; ++i) rho_ += v[i];
  rho_ /= static_cast<double>(init_samples_ - 2 * h);  // (R)
  initial_mean_ = MeanOfFirst(samples_, init_samples_);
  // A noise-free log (a simulation without noise) has rho at the rounding of (V):
  // the threshold is then relative to that rounding's bound, 4 eps n max|x - x_0|^2 /
  // (m - 1) with a margin of 4 over the estimate at (V), so that only what changes
  // beyond rounding counts as motion.
  Eigen::Vector3d deviation = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : samples_) {
    deviation = deviation.cwiseMax((x - samples_.front()).cwiseAbs());
  }
  const double rounding = 4.0 * std::numeric_limits<double>::epsilon() *
                          static_cast<double>(samples_.size()) /
                          static_cast<double>(2 * half_window_);
  rho_ = rho_.cwiseMax(rounding * deviation.cwiseProduct(deviation));
  // An axis that never changes at all (rho = 0 even at the bound) sees no motion.
  ratio_.assign(v.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      if (rho_[a] > 0.0) ratio_[i] = std::max(ratio_[i], v[i][a] / rho_[a]);  // (M)
    }
  }
}

MovingVarianceDetector MovingVarianceDetector::WithSamples(
    std::span<const Eigen::Vector3d> samples) const {
  CheckSeries(t_, samples);
  MovingVarianceDetector other = *this;
  other.samples_.assign(samples.begin(), samples.end());
  other.initial_mean_ = MeanOfFirst(samples, init_samples_);
  return other;
}

bool MovingVarianceDetector::IsStatic(std::size_t i, double multiplier) const {
  return i < init_samples_ || ratio_[i] <= multiplier;
}

LogInterval MovingVarianceDetector::RunInterval(std::size_t begin,
                                                std::size_t end) const {
  const std::size_t h = half_window_;
  const std::size_t cut_begin = begin > 0 ? h : 0;
  const std::size_t cut_end = end < t_.size() ? h : 0;
  if (end - begin < cut_begin + cut_end + 2) {
    LogInterval run = IntervalOf(t_, samples_, begin, end);
    run.used = false;
    run.reason = "too short: static for " + ReadableNumber(run.end_s - run.start_s) +
                 " s, less than two samples left inside the margins of " +
                 std::to_string(h) + " samples";
    return run;
  }
  LogInterval interval = IntervalOf(t_, samples_, begin + cut_begin, end - cut_end);
  const double duration_s = interval.end_s - interval.start_s;
  if (duration_s < options_.min_interval_s) {
    interval.used = false;
    interval.reason = "too short: " + ReadableNumber(duration_s) +
                      " s < min_interval_s " + NumberText(options_.min_interval_s) + " s";
  }
  return interval;
}

std::vector<LogInterval> MovingVarianceDetector::StaticIntervals(
    double multiplier) const {
  if (!std::isfinite(multiplier) || multiplier <= 0.0) {
    Reject("multiplier", multiplier, "must be > 0");
  }
  std::vector<LogInterval> intervals;
  const std::size_t n = t_.size();
  for (std::size_t i = 0; i < n;) {
    if (!IsStatic(i, multiplier)) {
      ++i;
      continue;
    }
    const std::size_t begin = i;
    while (i < n && IsStatic(i, multiplier)) ++i;
    intervals.push_back(RunInterval(begin, i));
  }
  return intervals;
}

std::vector<LogInterval> MovingVarianceDetector::RateSegments(
    double multiplier, const RateOptions& rate) const {
  if (!std::isfinite(rate.table_rate) || rate.table_rate <= 0.0) {
    Reject("table_rate", rate.table_rate, "must be > 0");
  }
  if (!(rate.tolerance > 0.0 && rate.tolerance < 0.5)) {
    Reject("tolerance", rate.tolerance, "must be in (0, 0.5)");
  }
  std::vector<LogInterval> segments = StaticIntervals(multiplier);
  const double band = rate.tolerance * rate.table_rate;
  for (LogInterval& s : segments) {
    const double omega = (s.mean - initial_mean_).norm();
    if (std::abs(omega - rate.table_rate) <= band) {
      s.kind = IntervalKind::kRotation;
    } else if (omega > band && s.used) {
      s.used = false;
      s.reason = "turning at " + ReadableNumber(omega) +
                 ", neither at rest (<= " + ReadableNumber(band) +
                 ") nor at the table rate " + ReadableNumber(rate.table_rate) + " +- " +
                 ReadableNumber(band);
    }
  }
  return segments;
}

}  // namespace mpcal::experiments
