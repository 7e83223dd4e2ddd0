#include "experiments/engine/accumulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpcal::experiments {

void RunningMoments::Add(double x) {  // [Welford1962]
  ++count;
  const double delta = x - mean;
  mean += delta / static_cast<double>(count);
  m2 += delta * (x - mean);
}

void RunningMoments::Merge(const RunningMoments& other) {  // [Chan1979]
  if (other.count == 0) return;
  if (count == 0) {
    *this = other;
    return;
  }
  const double n_a = static_cast<double>(count), n_b = static_cast<double>(other.count);
  const double n = n_a + n_b;
  const double delta = other.mean - mean;
  mean += delta * (n_b / n);
  m2 += other.m2 + delta * delta * (n_a * n_b / n);
  count += other.count;
}

double RunningMoments::SampleVariance() const {
  return count < 2 ? 0.0 : m2 / static_cast<double>(count - 1);
}

void SensorAccumulator::Add(const estimators::Estimate& estimate,
                            const estimators::ParamVector& truth,
                            const SpecLimits& spec) {
  ++status_count[static_cast<std::size_t>(estimate.status)];
  if (!estimate.ok()) return;
  const int bin = std::min(estimate.iterations, kMaxIterationsTracked - 1);
  ++iteration_count[static_cast<std::size_t>(bin)];
  bool all_within = true;
  for (std::size_t j = 0; j < error.size(); ++j) {
    const double e = estimate.xi[static_cast<int>(j)] - truth[static_cast<int>(j)];
    error[j].Add(e);
    squared_error[j].Add(e * e);
    abs_error[j].Add(std::abs(e));
    if (!spec[j]) continue;
    const bool within = std::abs(e) <= *spec[j];
    within_spec[j] += within ? 1 : 0;
    all_within &= within;
  }
  all_within_spec += all_within ? 1 : 0;
}

void SensorAccumulator::AddFrameRotation(const Eigen::Vector3d& error_rad) {
  for (int a = 0; a < 3; ++a) {
    frame_rotation_error[static_cast<std::size_t>(a)].Add(error_rad[a]);
    frame_rotation_squared_error[static_cast<std::size_t>(a)].Add(error_rad[a] *
                                                                  error_rad[a]);
    frame_rotation_abs_error[static_cast<std::size_t>(a)].Add(std::abs(error_rad[a]));
  }
}

void SensorAccumulator::Merge(const SensorAccumulator& other) {
  for (std::size_t j = 0; j < error.size(); ++j) {
    error[j].Merge(other.error[j]);
    squared_error[j].Merge(other.squared_error[j]);
    abs_error[j].Merge(other.abs_error[j]);
    within_spec[j] += other.within_spec[j];
  }
  all_within_spec += other.all_within_spec;
  for (std::size_t a = 0; a < frame_rotation_error.size(); ++a) {
    frame_rotation_error[a].Merge(other.frame_rotation_error[a]);
    frame_rotation_squared_error[a].Merge(other.frame_rotation_squared_error[a]);
    frame_rotation_abs_error[a].Merge(other.frame_rotation_abs_error[a]);
  }
  for (std::size_t s = 0; s < status_count.size(); ++s)
    status_count[s] += other.status_count[s];
  for (std::size_t k = 0; k < iteration_count.size(); ++k) {
    iteration_count[k] += other.iteration_count[k];
  }
}

std::int64_t SensorAccumulator::ok() const {
  return status_count[static_cast<std::size_t>(estimators::Status::kConverged)];
}

std::int64_t SensorAccumulator::failed() const {
  std::int64_t total = 0;
  for (std::int64_t c : status_count) total += c;
  return total - ok();
}

void StudyAccumulator::Merge(const StudyAccumulator& other) {
  // An empty side takes the other's cells; two non-empty sides must agree.
  const bool cells_agree = other.navigation.size() == navigation.size() ||
                           (other.navigation.empty() && other.trials == 0) ||
                           (navigation.empty() && trials == 0);
  if (!cells_agree) {
    throw std::invalid_argument("StudyAccumulator::Merge: navigation cells differ");
  }
  for (std::size_t s = 0; s < sensors.size(); ++s) sensors[s].Merge(other.sensors[s]);
  trials += other.trials;
  if (navigation.empty()) navigation.resize(other.navigation.size());
  for (std::size_t c = 0; c < other.navigation.size(); ++c) {
    navigation[c].Merge(other.navigation[c]);
  }
}

std::optional<std::string> AccumulatorInconsistency(const StudyAccumulator& a) {
  for (const SensorAccumulator& s : a.sensors) {
    const std::int64_t fits = s.ok() + s.failed();
    if (fits != a.trials && fits != 0) return "fits and trials disagree";
    std::int64_t iterations = 0;
    for (const std::int64_t n : s.iteration_count) iterations += n;
    bool moments_ok = iterations == s.ok();
    for (std::size_t k = 0; k < s.error.size(); ++k) {
      moments_ok &= s.error[k].count == s.ok() && s.squared_error[k].count == s.ok();
    }
    const std::int64_t rotations = s.frame_rotation_error[0].count;
    for (std::size_t k = 0; k < s.frame_rotation_error.size(); ++k) {
      moments_ok &= s.frame_rotation_error[k].count == rotations &&
                    s.frame_rotation_squared_error[k].count == rotations;
    }
    moments_ok &= rotations == 0 || rotations == s.ok();
    if (!moments_ok) return "the moments do not count the converged fits";
    for (std::size_t k = 0; k < s.abs_error.size(); ++k) {
      if (!s.abs_error[k].empty() && s.abs_error[k].count() != s.ok()) {
        return "a sketch does not count the converged fits";
      }
      if (s.within_spec[k] > s.ok()) return "more fits within spec than converged";
    }
    for (const QuantileSketch& q : s.frame_rotation_abs_error) {
      if (!q.empty() && q.count() != rotations) {
        return "a sketch does not count the frame rotations";
      }
    }
    if (s.all_within_spec > s.ok()) return "more fits within spec than converged";
  }
  for (const MagnitudeStatistics& c : a.navigation) {
    if (c.moments.count > a.trials)
      return "a navigation cell counts more than the trials";
    if (c.sketch.count() != c.moments.count || c.squared.count != c.moments.count) {
      return "a navigation cell's sketch does not count its moments";
    }
  }
  return std::nullopt;
}

}  // namespace mpcal::experiments
