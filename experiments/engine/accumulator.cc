// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/accumulator.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace mpcal::experiments {
namespace {

// Merges the fields of `from` into those of `into`, each by its own rule: counts
// add, leaves (moments, sketches) and states merge themselves, arrays element by
// element, a list of cells cell by cell (an empty list takes the other's cells).
struct MergeFields {
  void operator()(const char*, std::int64_t& into, std::int64_t from) { into += from; }
  template <class T>
  requires requires(T& a, const T& b) { a.Merge(b); }
  void operator()(const char*, T& into, const T& from) { into.Merge(from); }
  template <class T, std::size_t N>
  void operator()(const char* name, std::array<T, N>& into,
                  const std::array<T, N>& from) {
    for (std::size_t k = 0; k < N; ++k) (*this)(name, into[k], from[k]);
  }
  template <class T>
  void operator()(const char* name, std::vector<T>& into, const std::vector<T>& from) {
    if (into.empty()) into.resize(from.size());
    if (!from.empty() && from.size() != into.size()) {
      throw std::invalid_argument(std::string("Merge: ") + name + " differ in length");
    }
    for (std::size_t k = 0; k < from.size(); ++k) (*this)(name, into[k], from[k]);
  }
};

}  // namespace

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

bool RunningMoments::operator==(const RunningMoments& other) const {
  return count == other.count &&
         std::bit_cast<std::uint64_t>(mean) == std::bit_cast<std::uint64_t>(other.mean) &&
         std::bit_cast<std::uint64_t>(m2) == std::bit_cast<std::uint64_t>(other.m2);
}

bool RunningMax::Admits(std::int64_t count, double value) {
  return count >= 0 && std::isfinite(value) && value >= 0.0 &&
         (count > 0 || value == 0.0);
}

bool RunningMax::operator==(const RunningMax& other) const {
  return count == other.count &&
         std::bit_cast<std::uint64_t>(value) == std::bit_cast<std::uint64_t>(other.value);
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
    abs_error_max[j].Add(std::abs(e));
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
    frame_rotation_abs_error_max[static_cast<std::size_t>(a)].Add(std::abs(error_rad[a]));
  }
}

void SensorAccumulator::Merge(const SensorAccumulator& other) {
  MergeFields merge;
  VisitFields(merge, *this, other);
}

void MagnitudeStatistics::Merge(const MagnitudeStatistics& other) {
  MergeFields merge;
  VisitFields(merge, *this, other);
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
  MergeFields merge;
  VisitFields(merge, *this, other);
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
    for (const RunningMax& m : s.abs_error_max) {
      if (m.count != 0 && m.count != s.ok()) {
        return "a maximum does not count the converged fits";
      }
    }
    for (const RunningMax& m : s.frame_rotation_abs_error_max) {
      if (m.count != 0 && m.count != rotations) {
        return "a maximum does not count the frame rotations";
      }
    }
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
