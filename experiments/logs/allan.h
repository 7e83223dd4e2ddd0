// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Overlapping Allan deviation of a uniformly sampled series, with confidence
// intervals — the standard look at a sensor's noise processes [IEEE952].
//
// For samples y_0 .. y_{N-1} at fs (tau_0 = 1/fs) and a cluster size m (tau = m
// tau_0), with the running sums X_0 = 0, X_j = sum_{k<j} y_k (the "phase"):
//
//                      1          N-2m
//   avar(m) = ------------------  sum  (X_{j+2m} - 2 X_{j+m} + X_j)^2          (A)
//             2 m^2 (N - 2m + 1)  j=0
//
// i.e. half the mean square difference of adjacent m-sample averages, over all
// N - 2m + 1 overlapping pairs [Riley2008], 1 <= m <= N/2. The series'
// mean is removed first (it does not change (A)) so the sums stay small.
//
// Confidence interval: avar ~ avar_true chi^2_edf / edf, with the equivalent
// degrees of freedom of the simple approximate formulas of [Riley2008, Table 5]
// (after [Howe1981]), in terms of N_x = N + 1 phase points and the dominant
// power-law noise chosen by the caller:
//
//   white FM (white noise, ARW):
//     edf = [3 (N_x - 1) / (2m) - 2 (N_x - 2) / N_x] 4 m^2 / (4 m^2 + 5)
//   flicker FM (the bias-instability floor):
//     edf = 2 (N_x - 2)^2 / (2.3 N_x - 4.9)                (m = 1)
//     edf = 5 N_x^2 / (4 m (N_x + 3m))                     (m >= 2)
//   random-walk FM (rate random walk):
//     edf = (N_x - 2) / (m (N_x - 3)^2) [(N_x - 1)^2 - 3 m (N_x - 1) + 4 m^2]
//
// (Some transcriptions drop the square of (N_x - 2) in the m = 1 flicker formula;
// without it edf ~ 0.87 for any N.)
// edf >= 1 always (a single term is exactly chi^2_1; a sum of squares of
// correlated normals has edf >= 1), so a formula's value below 1 — or a single
// term — gives 1. The two-sided interval at confidence p is
//
//   [edf avar / chi2_{(1+p)/2}(edf),  edf avar / chi2_{(1-p)/2}(edf)]    (CI)
//
// [Riley2008, Eq. (45)], chi-square quantiles from Boost.Math; the deviation's
// interval is its square root. Greenhall's exact EDF algorithm [Greenhall2003] would
// be sharper for mixed noise; the simple formulas are the usual default of Allan
// analysis software [Riley2008], and they only set the error bars.
//
// The series is a recorded log's axis or, for a study's noise model, what
// GenerateNoiseSeries (sim/noise_process.h) draws; this file depends on neither.

#include <cstdint>
#include <span>
#include <vector>

namespace mpcal::experiments {

// The noise type whose EDF formula sets the confidence interval.
enum class AllanNoise {
  kWhiteFm,       // alpha = 0: white noise (angle / velocity random walk)
  kFlickerFm,     // alpha = -1: flicker (bias instability floor)
  kRandomWalkFm,  // alpha = -2: rate random walk
};

struct AllanOptions {
  double sample_rate_hz = 0.0;  // fs > 0: tau = m / fs
  // Cluster sizes m, each in [1, N/2], in any order; empty: OctaveClusterSizes(N).
  std::vector<std::int64_t> cluster_sizes;
  double confidence = 0.6826894921370859;  // in (0, 1); default: +-1 sigma
  AllanNoise edf_noise = AllanNoise::kWhiteFm;
};

struct AllanPoint {
  std::int64_t m = 0;      // cluster size [samples]
  double tau_s = 0.0;      // m / fs
  double deviation = 0.0;  // sqrt(avar), (A) [units of y]
  std::int64_t terms = 0;  // N - 2m + 1 overlapping differences
  double edf = 0.0;        // equivalent degrees of freedom
  double lower = 0.0;      // (CI) on the deviation
  double upper = 0.0;
};

// m = 1, 2, 4, ..., the largest power of two <= n/2 (empty for n < 2).
std::vector<std::int64_t> OctaveClusterSizes(std::int64_t n);

// The EDF above for n samples (n >= 2) and 1 <= m <= n/2. Throws
// std::invalid_argument otherwise.
double AllanEdf(std::int64_t n, std::int64_t m, AllanNoise noise);

// One point per cluster size, in the order given (octaves ascending by default).
// Throws std::invalid_argument naming the field: fs not finite or <= 0, confidence
// not in (0, 1), y with fewer than 2 samples or a non-finite one (its index), a
// cluster size outside [1, N/2].
std::vector<AllanPoint> OverlappingAllanDeviation(std::span<const double> y,
                                                  const AllanOptions& options);

}  // namespace mpcal::experiments
