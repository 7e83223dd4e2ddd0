#include "experiments/engine/accumulator.h"

#include <algorithm>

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
                            const estimators::ParamVector& truth) {
  ++status_count[static_cast<std::size_t>(estimate.status)];
  if (!estimate.ok()) return;
  const int bin = std::min(estimate.iterations, kMaxIterationsTracked - 1);
  ++iteration_count[static_cast<std::size_t>(bin)];
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const double e = estimate.xi[j] - truth[j];
    error[static_cast<std::size_t>(j)].Add(e);
    squared_error[static_cast<std::size_t>(j)].Add(e * e);
  }
}

void SensorAccumulator::AddFrameRotation(const Eigen::Vector3d& error_rad) {
  for (int a = 0; a < 3; ++a) {
    frame_rotation_error[static_cast<std::size_t>(a)].Add(error_rad[a]);
    frame_rotation_squared_error[static_cast<std::size_t>(a)].Add(error_rad[a] *
                                                                  error_rad[a]);
  }
}

void SensorAccumulator::Merge(const SensorAccumulator& other) {
  for (std::size_t j = 0; j < error.size(); ++j) {
    error[j].Merge(other.error[j]);
    squared_error[j].Merge(other.squared_error[j]);
  }
  for (std::size_t a = 0; a < frame_rotation_error.size(); ++a) {
    frame_rotation_error[a].Merge(other.frame_rotation_error[a]);
    frame_rotation_squared_error[a].Merge(other.frame_rotation_squared_error[a]);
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
  for (std::size_t s = 0; s < sensors.size(); ++s) sensors[s].Merge(other.sensors[s]);
  trials += other.trials;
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
  }
  return std::nullopt;
}

}  // namespace mpcal::experiments
