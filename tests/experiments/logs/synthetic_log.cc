// SPDX-License-Identifier: BSD-3-Clause
#include "tests/experiments/logs/synthetic_log.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace mpcal::experiments::testing {
namespace {

// The true value at time t, walking forward through the dwells and transitions
// (`segment` remembers where the previous call was: times only increase).
class Schedule {
 public:
  Schedule(const std::vector<Dwell>& dwells, double transition_s)
      : dwells_(dwells), transition_s_(transition_s) {}

  Eigen::Vector3d ValueAt(double t) {
    while (segment_ + 1 < dwells_.size() &&
           t >= start_ + dwells_[segment_].duration_s + transition_s_) {
      start_ += dwells_[segment_].duration_s + transition_s_;
      ++segment_;
    }
    const double into = t - start_ - dwells_[segment_].duration_s;
    if (into <= 0.0 || segment_ + 1 == dwells_.size()) return dwells_[segment_].value;
    const double s = (1.0 - std::cos(std::numbers::pi * into / transition_s_)) / 2.0;
    return (1.0 - s) * dwells_[segment_].value + s * dwells_[segment_ + 1].value;
  }

  double Duration() const {
    double total = 0.0;
    for (const Dwell& d : dwells_) total += d.duration_s;
    return total + transition_s_ * static_cast<double>(dwells_.size() - 1);
  }

  std::vector<TrueDwell> TrueDwells(double end_s) const {
    std::vector<TrueDwell> truth;
    double start = 0.0;
    for (const Dwell& d : dwells_) {
      if (d.duration_s > 0.0) truth.push_back({start, start + d.duration_s, d.value});
      start += d.duration_s + transition_s_;
    }
    truth.back().end_s = end_s;
    return truth;
  }

 private:
  const std::vector<Dwell>& dwells_;
  double transition_s_;
  std::size_t segment_ = 0;
  double start_ = 0.0;
};

}  // namespace

Eigen::Vector3d TrueReading(const Eigen::Vector3d& value,
                            const SyntheticOptions& options) {
  return Eigen::Vector3d::Constant(options.offset_counts) + options.bias_counts +
         options.counts_per_unit * value;
}

SyntheticLog MakeSyntheticLog(const std::vector<Dwell>& dwells,
                              const SyntheticOptions& options) {
  Schedule schedule(dwells, options.transition_s);
  std::mt19937_64 random(options.seed);
  std::uniform_real_distribution<double> jitter(-options.jitter, options.jitter);
  std::normal_distribution<double> noise(0.0, options.noise_counts);
  const double period_s = 1.0 / options.rate_hz;
  const double duration_s = schedule.Duration();
  SyntheticLog log;
  log.text = "t,x,y,z\n";
  char row[128];
  // On a grid of microseconds, the resolution of the text: the times the reader
  // gets back are the times the signal was generated at.
  const auto microseconds = [](double t) { return std::round(t * 1e6) / 1e6; };
  for (double t = 0.0; t <= duration_s;
       t = microseconds(t + period_s * (1.0 + jitter(random)))) {
    const Eigen::Vector3d reading = TrueReading(schedule.ValueAt(t), options);
    long counts[3];
    for (int a = 0; a < 3; ++a) counts[a] = std::lround(reading[a] + noise(random));
    std::snprintf(row, sizeof(row), "%.6f,%ld,%ld,%ld\n", t, counts[0], counts[1],
                  counts[2]);
    log.text += row;
    log.end_s = t;
  }
  log.dwells = schedule.TrueDwells(log.end_s);
  return log;
}

}  // namespace mpcal::experiments::testing
