// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/accumulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace mpcal::experiments {
namespace {

std::vector<double> Sample(int n, double offset) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z(0.0, 1.0);  // test data only
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(offset + 1e-3 * z(rng));
  return x;
}

// Two-pass reference, in long double.
std::pair<double, double> MeanAndVariance(const std::vector<double>& x) {
  long double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<long double>(x.size());
  long double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return {static_cast<double>(mean), static_cast<double>(ss / (x.size() - 1))};
}

// A large common offset (1e3 against a spread of 1e-3) is where naive sums of
// squares lose every digit; Welford + Chan keep ~1e-9 relative (offset/spread *
// eps * sqrt(n) ~ 1e6 * 2e-16 * 1e2).
TEST(RunningMoments, AccurateUnderALargeOffsetWhenMergedInBlocks) {
  const std::vector<double> x = Sample(10000, 1e3);
  RunningMoments whole, merged, block;
  for (std::size_t i = 0; i < x.size(); ++i) {
    whole.Add(x[i]);
    block.Add(x[i]);
    if ((i + 1) % 256 == 0 || i + 1 == x.size()) {
      merged.Merge(block);
      block = {};
    }
  }
  const auto [mean, variance] = MeanAndVariance(x);
  for (const RunningMoments& m : {whole, merged}) {
    EXPECT_EQ(m.count, 10000);
    EXPECT_NEAR(m.mean, mean, 1e-12 * 1e3);
    EXPECT_NEAR(m.SampleVariance(), variance, 1e-6 * variance);
  }
}

TEST(RunningMoments, MergeWithEmptyIsIdentity) {
  RunningMoments a;
  a.Add(1.0);
  a.Add(3.0);
  RunningMoments b = a;
  b.Merge(RunningMoments{});
  EXPECT_EQ(b.mean, a.mean);
  EXPECT_EQ(b.m2, a.m2);
  RunningMoments c;
  c.Merge(a);
  EXPECT_EQ(c.mean, 2.0);
  EXPECT_EQ(c.SampleVariance(), 2.0);
}

TEST(SensorAccumulator, FailedFitsAreCountedNotAveraged) {
  SensorAccumulator acc;
  estimators::Estimate good;
  good.status = estimators::Status::kConverged;
  good.iterations = 3;
  good.xi.setConstant(2.0);
  estimators::Estimate bad =
      estimators::FailedEstimate(estimators::Status::kSingularDesign, "x");
  bad.xi.setConstant(1e300);
  const estimators::ParamVector truth = estimators::ParamVector::Constant(1.0);
  acc.Add(good, truth);
  acc.Add(bad, truth);
  acc.Add(bad, truth);
  EXPECT_EQ(acc.ok(), 1);
  EXPECT_EQ(acc.failed(), 2);
  EXPECT_EQ(
      acc.status_count[static_cast<std::size_t>(estimators::Status::kSingularDesign)], 2);
  EXPECT_EQ(acc.iteration_count[3], 1);
  EXPECT_EQ(acc.error[0].mean, 1.0);
  EXPECT_EQ(acc.squared_error[0].mean, 1.0);
}

// A sensor of `fits` fits (every seventh failed), errors of spread `scale` drawn
// from `seed`, with the frame rotation's errors when `rotation`, and a spec on two
// parameters: every field of the accumulator is filled through Add.
SensorAccumulator SomeSensor(int fits, double scale, unsigned seed, bool rotation) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);  // test data only
  SpecLimits spec{};
  spec[1] = 0.5 * scale;
  spec[4] = scale;
  SensorAccumulator a;
  const estimators::ParamVector truth = estimators::ParamVector::Constant(0.25);
  for (int k = 0; k < fits; ++k) {
    estimators::Estimate e;
    e.status =
        k % 7 == 6 ? estimators::Status::kMaxIterations : estimators::Status::kConverged;
    e.iterations = 2 + k % 40;
    for (int j = 0; j < estimators::kNumParams; ++j) e.xi[j] = 0.25 + scale * z(rng);
    a.Add(e, truth, spec);
    if (rotation && e.ok()) {
      a.AddFrameRotation(Eigen::Vector3d(z(rng), z(rng), z(rng)) * 1e-3);
    }
  }
  return a;
}

// The merge as release 0.1 wrote it, field by field (and the maxima, added since,
// by their own merge): the oracle the walk of the field list must equal bit for bit.
void ReleaseMerge(SensorAccumulator& a, const SensorAccumulator& b) {
  for (std::size_t j = 0; j < a.abs_error_max.size(); ++j) {
    a.abs_error_max[j].Merge(b.abs_error_max[j]);
  }
  for (std::size_t k = 0; k < a.frame_rotation_abs_error_max.size(); ++k) {
    a.frame_rotation_abs_error_max[k].Merge(b.frame_rotation_abs_error_max[k]);
  }
  for (std::size_t j = 0; j < a.error.size(); ++j) {
    a.error[j].Merge(b.error[j]);
    a.squared_error[j].Merge(b.squared_error[j]);
    a.abs_error[j].Merge(b.abs_error[j]);
    a.within_spec[j] += b.within_spec[j];
  }
  a.all_within_spec += b.all_within_spec;
  for (std::size_t k = 0; k < a.frame_rotation_error.size(); ++k) {
    a.frame_rotation_error[k].Merge(b.frame_rotation_error[k]);
    a.frame_rotation_squared_error[k].Merge(b.frame_rotation_squared_error[k]);
    a.frame_rotation_abs_error[k].Merge(b.frame_rotation_abs_error[k]);
  }
  for (std::size_t s = 0; s < a.status_count.size(); ++s) {
    a.status_count[s] += b.status_count[s];
  }
  for (std::size_t k = 0; k < a.iteration_count.size(); ++k) {
    a.iteration_count[k] += b.iteration_count[k];
  }
}

// Blocks of different sizes (one past the sketch's exact capacity, so the merge
// converts to the histogram), with and without the frame rotation, merged in block
// order: the field list's merge gives release 0.1's bits (== compares the doubles'
// bits and the sketches' multisets).
TEST(SensorAccumulator, MergeByTheFieldListIsTheReleasedMerge) {
  for (const bool rotation : {false, true}) {
    SensorAccumulator walked, released;
    unsigned seed = 1;
    for (const int fits : {5, 1, 300, 0, 900, 64}) {
      const SensorAccumulator block = SomeSensor(fits, 1e-3 * seed, seed, rotation);
      ++seed;
      walked.Merge(block);
      ReleaseMerge(released, block);
      EXPECT_EQ(walked, released) << fits << " fits";
    }
    EXPECT_FALSE(walked.abs_error[0].exact());
    EXPECT_EQ(walked.has_frame_rotation(), rotation);
    walked.Merge(walked);  // a merge with itself, as the sketch allows
    ReleaseMerge(released, SensorAccumulator(released));
    EXPECT_EQ(walked, released);
  }
}

// The study's merge: every sensor, the trials and the navigation cells; a side
// with no trials and no cells takes the other's cells, two lists of cells must
// agree in length.
TEST(StudyAccumulator, MergesSensorsTrialsAndCells) {
  StudyAccumulator a, b;
  a.trials = b.trials = 10;
  a.sensors[0] = SomeSensor(10, 1e-3, 1, false);
  b.sensors[0] = SomeSensor(10, 2e-3, 2, false);
  b.sensors[1] = SomeSensor(10, 3e-3, 3, true);
  a.navigation.resize(2);
  b.navigation.resize(2);
  for (int k = 0; k < 10; ++k) {
    a.navigation[0].Add(0.1 * k);
    b.navigation[1].Add(std::nextafter(0.3 * k, 1e9));
  }
  StudyAccumulator merged = a;
  merged.Merge(b);
  EXPECT_EQ(merged.trials, 20);
  SensorAccumulator sensor = a.sensors[0];
  ReleaseMerge(sensor, b.sensors[0]);
  EXPECT_EQ(merged.sensors[0], sensor);
  EXPECT_EQ(merged.sensors[1], b.sensors[1]);
  MagnitudeStatistics cell = a.navigation[1];
  cell.moments.Merge(b.navigation[1].moments);
  cell.squared.Merge(b.navigation[1].squared);
  cell.sketch.Merge(b.navigation[1].sketch);
  EXPECT_EQ(merged.navigation[1], cell);

  StudyAccumulator empty;
  empty.Merge(a);
  EXPECT_EQ(empty, a);
  StudyAccumulator no_cells = a;
  no_cells.Merge(StudyAccumulator{});
  EXPECT_EQ(no_cells, a);
  StudyAccumulator three = b;
  three.navigation.resize(3);
  EXPECT_THROW(a.Merge(three), std::invalid_argument);
  StudyAccumulator trials_without_cells = b;
  trials_without_cells.navigation.clear();
  EXPECT_THROW(a.Merge(trials_without_cells), std::invalid_argument);
}

// The worst |e| of each parameter and of the frame rotation: the largest of the
// values added, exactly (an exact sketch holds them all: its last is the largest),
// and the same bits for any grouping of the merges (the maximum of a set).
TEST(SensorAccumulator, TheMaximumIsTheWorstErrorForAnyGrouping) {
  const SensorAccumulator a = SomeSensor(40, 1e-3, 7, true);
  for (std::size_t j = 0; j < a.abs_error_max.size(); ++j) {
    EXPECT_EQ(a.abs_error_max[j].count, a.ok());
    EXPECT_EQ(a.abs_error_max[j].value, a.abs_error[j].exact_values().back());
  }
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.frame_rotation_abs_error_max[k].value,
              a.frame_rotation_abs_error[k].exact_values().back());
  }
  const SensorAccumulator b = SomeSensor(30, 4e-3, 8, true);
  const SensorAccumulator c = SomeSensor(20, 2e-3, 9, true);
  SensorAccumulator ab_c = a, a_bc = a, bc = b, c_ba = c;
  ab_c.Merge(b);
  ab_c.Merge(c);
  bc.Merge(c);
  a_bc.Merge(bc);
  SensorAccumulator ba = b;
  ba.Merge(a);
  c_ba.Merge(ba);
  for (std::size_t j = 0; j < a.abs_error_max.size(); ++j) {
    EXPECT_EQ(ab_c.abs_error_max[j], a_bc.abs_error_max[j]);
    EXPECT_EQ(ab_c.abs_error_max[j], c_ba.abs_error_max[j]);
    EXPECT_EQ(ab_c.abs_error_max[j].value, ab_c.abs_error[j].exact_values().back());
  }
  EXPECT_EQ(ab_c.frame_rotation_abs_error_max, c_ba.frame_rotation_abs_error_max);
  EXPECT_TRUE(RunningMax::Admits(0, 0.0));
  EXPECT_FALSE(RunningMax::Admits(0, 1.0));  // a maximum of nothing
  EXPECT_FALSE(RunningMax::Admits(1, -1.0));
  EXPECT_FALSE(RunningMax::Admits(1, std::numeric_limits<double>::infinity()));
}

}  // namespace
}  // namespace mpcal::experiments
