// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Streaming statistics of the estimation errors, mergeable in a fixed order.
//
// A block of trials is reduced in trial order and blocks are merged in block
// order, so the result is the same bits for any number of threads or processes and
// after a resume. Welford's update [Welford1962] inside a block and Chan's pairwise
// merge [Chan1979] across blocks keep the variance accurate even when the errors
// have a large common offset (e.g. SPM's th, which it does not estimate).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "estimators/model/estimate.h"
#include "experiments/engine/quantile_sketch.h"
#include "experiments/engine/state_fields.h"

namespace mpcal::experiments {

// Count, mean and sum of squared deviations of a stream of numbers.
struct RunningMoments {
  std::int64_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;  // sum (x - mean)^2

  void Add(double x);
  void Merge(const RunningMoments& other);
  double SampleVariance() const;  // m2 / (count - 1); 0 for count < 2
  // The same bits (the engine promises bits: -0 is not +0 here).
  bool operator==(const RunningMoments& other) const;
};

// The largest of a stream of magnitudes, with how many it has seen. Its merge (the
// larger value, the counts added) is exact and does not depend on the order or
// grouping: the same bits for any thread count, shard split or resume.
struct RunningMax {
  std::int64_t count = 0;
  double value = 0.0;  // the largest magnitude added; 0 before the first

  void Add(double magnitude) {  // finite, >= 0
    ++count;
    value = std::max(value, magnitude);
  }
  void Merge(const RunningMax& other) {
    count += other.count;
    value = std::max(value, other.value);
  }
  // Whether Add can make (count, value): count >= 0, value finite and >= 0, and 0
  // when count is 0 (what a reader checks of a file).
  static bool Admits(std::int64_t count, double value);
  bool operator==(const RunningMax& other) const;  // the same bits
};

// The largest acceptable |xi_hat - xi| of each parameter [SI]; absent: no limit.
using SpecLimits = std::array<std::optional<double>, estimators::kNumParams>;

// Per sensor: for each parameter the moments of the error e = xi_hat - xi and of
// e^2 (the latter gives the CI of the mean squared error), the quantiles and the
// largest of |e|, the trials within a spec, plus fit accounting.
struct SensorAccumulator {
  static constexpr int kMaxIterationsTracked = 32;  // last bin: >= 31 iterations

  std::array<RunningMoments, estimators::kNumParams> error;
  std::array<RunningMoments, estimators::kNumParams> squared_error;
  std::array<std::int64_t, estimators::kNumStatuses> status_count{};
  std::array<std::int64_t, kMaxIterationsTracked> iteration_count{};
  // The gyroscope by integration only: the error of its frame rotation rho
  // (estimators/gyro/gyro_frame_model.h) [rad], for every converged fit; empty (count 0)
  // for every other method.
  std::array<RunningMoments, 3> frame_rotation_error;
  std::array<RunningMoments, 3> frame_rotation_squared_error;
  // |e| of every converged fit, per parameter (and of the frame rotation's error
  // with it). A sketch holding fewer than its moments' count (a checkpoint written
  // before sketches existed) gives no quantiles.
  std::array<QuantileSketch, estimators::kNumParams> abs_error;
  std::array<QuantileSketch, 3> frame_rotation_abs_error;
  // The yield: per parameter with a limit, the converged fits with |e| <= limit;
  // and the converged fits with every limited parameter within. A failed fit is
  // never within.
  std::array<std::int64_t, estimators::kNumParams> within_spec{};
  std::int64_t all_within_spec = 0;
  // The worst |e| of the converged fits, per parameter (and of the frame rotation's
  // error with it). One counting fewer than its moments (a file of release 0.1,
  // which did not have it) gives no maximum.
  std::array<RunningMax, estimators::kNumParams> abs_error_max;
  std::array<RunningMax, 3> frame_rotation_abs_error_max;

  // The field list (state_fields.h): Merge, the block codec and checkpoint.json
  // walk it. A new statistic is a member, its line here, its update in Add and its
  // column (output/summary.h); a new kind of leaf also its encoding in the block
  // codec and checkpoint.json.
  template <class V, class... S>
  static void VisitFields(V& v, S&... s) {
    v("error", s.error...);
    v("squared_error", s.squared_error...);
    v("status_count", s.status_count...);
    v("iteration_count", s.iteration_count...);
    v("frame_rotation_error", s.frame_rotation_error...);
    v("frame_rotation_squared_error", s.frame_rotation_squared_error...);
    v("abs_error", s.abs_error...);
    v("frame_rotation_abs_error", s.frame_rotation_abs_error...);
    v("within_spec", s.within_spec...);
    v("all_within_spec", s.all_within_spec...);
    v("abs_error_max", s.abs_error_max...);
    v("frame_rotation_abs_error_max", s.frame_rotation_abs_error_max...);
  }

  // Adds one fit; a failed fit is only counted, never enters the statistics.
  void Add(const estimators::Estimate& estimate, const estimators::ParamVector& truth,
           const SpecLimits& spec = {});
  // The frame rotation's error of a converged fit Add has counted.
  void AddFrameRotation(const Eigen::Vector3d& error_rad);
  // Whether the frame rotation's moments hold anything.
  bool has_frame_rotation() const { return frame_rotation_error[0].count > 0; }
  void Merge(const SensorAccumulator& other);  // every field by its own merge
  std::int64_t ok() const;
  std::int64_t failed() const;
  bool operator==(const SensorAccumulator&) const = default;  // every field
};

// One statistic of a magnitude x (a position error [m]): the moments of x and of
// x^2 (the RMS and its interval) and the quantiles.
struct MagnitudeStatistics {
  RunningMoments moments;
  RunningMoments squared;
  QuantileSketch sketch;

  void Add(double magnitude) {
    moments.Add(magnitude);
    squared.Add(magnitude * magnitude);
    sketch.Add(magnitude);
  }
  void Merge(const MagnitudeStatistics& other);
  bool operator==(const MagnitudeStatistics&) const = default;

  template <class V, class... S>
  static void VisitFields(V& v, S&... s) {
    v("moments", s.moments...);
    v("squared", s.squared...);
    v("sketch", s.sketch...);
  }
};

// The state of a study after a prefix of blocks: with the block index this is all a
// checkpoint needs.
inline constexpr int kMaxSensors = 2;
struct StudyAccumulator {
  std::array<SensorAccumulator, kMaxSensors> sensors;
  std::int64_t trials = 0;
  // The navigation error of the residuals, cell by cell in the layout of
  // NavigationCell (engine/navigation_trial.h); empty without a navigation section.
  std::vector<MagnitudeStatistics> navigation;

  // Two sides with navigation cells must have as many (an empty side, one of no
  // trials or of a study without a navigation section, takes the other's);
  // std::invalid_argument otherwise.
  void Merge(const StudyAccumulator& other);
  bool operator==(const StudyAccumulator&) const = default;

  template <class V, class... S>
  static void VisitFields(V& v, S&... s) {
    v("trials", s.trials...);
    v("sensors", s.sensors...);
    v("navigation", s.navigation...);
  }
};

// Whether the counts of an accumulator read from outside (a checkpoint, a shard, a
// rank's message) agree with each other: every sensor's fits (ok + failed) are the
// trials or none (a sensor the study does not have), and its moments and iteration
// histogram hold exactly its converged fits (the frame rotation's: those, or
// none), its sketches and maxima nothing or exactly those, its within-spec counts
// no more;
// every navigation cell counts no more than the trials, its sketch as its moments.
// What disagrees, in words; nullopt when all agree.
std::optional<std::string> AccumulatorInconsistency(const StudyAccumulator& a);

}  // namespace mpcal::experiments
