// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The noise coefficients of a sensor axis fitted to its overlapping Allan variance
// (allan.h): white noise N (angle / velocity random walk), bias instability B and rate
// random walk K [IEEE952, Annex C],
//
//   avar(tau) = N^2 / tau + (2 ln 2 / pi) B^2 + K^2 tau / 3                   (F)
//
//   N   [u / sqrt(Hz)] = [u sqrt(s)]     the white noise density (u: the axis' unit)
//   B   [u]                              the bias instability: the deviation's
//                                        flicker floor is 0.664 B
//   K   [u / sqrt(s)]                    the rate random walk: Var r(t) = K^2 t
//
// by weighted least squares on avar, linear in theta = (N^2, B^2, K^2): each octave i
// weighted by 1 / var(avar_i), var(avar_i) = 2 avar_F(tau_i)^2 / edf_i (avar ~
// avar_true chi^2_edf / edf, [Riley2008]), with edf_i by the formula of the term of
// (F) that dominates at tau_i (AllanEdf), and the model's avar, not the estimate, in
// the weight (an estimate below its mean would weigh itself up), iterated from the
// estimate's. Not IEEE 952's slope fits (a line of slope -1/2, 0, +1/2 read off the
// log-log plot in a region chosen by eye): the weighted fit uses every octave by its
// EDF, separates terms where they overlap (white noise and random walk around the
// minimum, which bias a read-off), and gives an interval. Every coefficient >= 0: of
// the subsets of the three terms whose fit is non-negative, the one of the smallest
// weighted residual.
//
// Interval: +-1 sigma of the fit, (A^T W A)^-1 for theta and sd(N) = sd(N^2) / (2 N)
// (the delta method), its lower end at least 0. The octaves' estimates are treated as
// independent; neighbouring ones share samples and are positively correlated, so the
// interval is approximate (narrower than the truth by up to that correlation).

#include <cstdint>
#include <span>

#include "experiments/logs/allan.h"

namespace mpcal::experiments {

struct NoiseCoefficient {
  double value = 0.0;  // 0 when the term is not in the fit
  double sigma = 0.0;  // +-1 sigma of the fit (0 when not fitted)
  bool fitted = false;
};

struct AllanNoiseFit {
  NoiseCoefficient white;        // N [u sqrt(s)]
  NoiseCoefficient instability;  // B [u]
  NoiseCoefficient random_walk;  // K [u / sqrt(s)]
};

// (F) fitted to `points` (OverlappingAllanDeviation's, of one series of n samples).
// Points of deviation 0 (a constant or coarsely quantised axis) are left out; with
// fewer than 2 others nothing is fitted. Throws std::invalid_argument for fewer than 2
// points or a deviation not finite or < 0.
AllanNoiseFit FitAllanNoise(std::span<const AllanPoint> points, std::int64_t n);

}  // namespace mpcal::experiments
