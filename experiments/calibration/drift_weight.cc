// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/drift_weight.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "experiments/logs/allan.h"

namespace mpcal::experiments {
namespace {

// One Allan point of one axis: cluster size, tau and the variance.
struct Point {
  std::int64_t m = 0;
  double tau = 0.0, avar = 0.0;
};

struct Levels {
  double Q = 0.0, R = 0.0;
};

// One weighted least-squares solve of (F), the weights edf_j / v_j^2 with v_j the
// model's variance at the previous levels (the measured one at the start), Q, R >= 0.
Levels Solve(const std::vector<Point>& points, std::int64_t n, const Levels* previous) {
  double qq = 0, qr = 0, rr = 0, qa = 0, ra = 0;
  for (const Point& p : points) {
    const double q = 1.0 / p.tau, r = p.tau / 3.0;
    double v = p.avar;
    AllanNoise noise = AllanNoise::kWhiteFm;
    if (previous) {
      const double white = previous->Q * q, walk = previous->R * r;
      if (white + walk > 0.0) v = white + walk;
      if (walk > white) noise = AllanNoise::kRandomWalkFm;
    }
    const double w = AllanEdf(n, p.m, noise) / (v * v);
    qq += w * q * q;
    qr += w * q * r;
    rr += w * r * r;
    qa += w * q * p.avar;
    ra += w * r * p.avar;
  }
  const double det = qq * rr - qr * qr;
  Levels l{det > 0.0 ? (qa * rr - ra * qr) / det : qa / qq,
           det > 0.0 ? (ra * qq - qa * qr) / det : 0.0};
  if (l.R < 0.0) {
    l = {qa / qq, 0.0};
  } else if (l.Q < 0.0) {
    l = {0.0, ra / rr};
  }
  return l;
}

// Iterations of Solve: weighting by the measured variances biases the fit low (a
// point that came out low gets more weight), so the weights are recomputed from the
// fitted model, with the EDF of the noise that dominates each point.
constexpr int kReweightings = 5;

void CheckIntervals(std::span<const double> t, const std::vector<LogInterval>& intervals,
                    const std::vector<std::size_t>& used) {
  for (std::size_t k = 0; k < used.size(); ++k) {
    const LogInterval& in = intervals.at(used[k]);
    if (in.begin >= in.end || in.end > t.size() ||
        (k > 0 && intervals.at(used[k - 1]).end > in.begin)) {
      throw std::invalid_argument(
          "IntervalMeanCovariance: interval " + std::to_string(k) +
          " is empty, beyond the log, or overlaps the one before");
    }
  }
}

}  // namespace

RandomWalkFit FitRandomWalk(std::span<const double> t,
                            std::span<const Eigen::Vector3d> samples, std::size_t end) {
  if (end < 4 || end > t.size() || end > samples.size() || !(t[end - 1] > t[0])) {
    throw std::invalid_argument(
        "FitRandomWalk: the stretch needs at least 4 samples of the log, in time order");
  }
  AllanOptions options;
  options.sample_rate_hz = static_cast<double>(end - 1) / (t[end - 1] - t[0]);
  std::vector<Point> points;
  std::vector<double> y(end);
  for (int axis = 0; axis < 3; ++axis) {
    for (std::size_t k = 0; k < end; ++k) y[k] = samples[k][axis];
    for (const AllanPoint& p : OverlappingAllanDeviation(y, options)) {
      if (p.deviation > 0.0) points.push_back({p.m, p.tau_s, p.deviation * p.deviation});
    }
  }
  RandomWalkFit fit;
  fit.points = static_cast<int>(points.size());
  if (points.empty()) return fit;  // a noise-free stretch
  const auto n = static_cast<std::int64_t>(end);
  Levels levels = Solve(points, n, nullptr);
  for (int k = 0; k < kReweightings; ++k) levels = Solve(points, n, &levels);  // (F)
  fit.white_density = std::sqrt(levels.Q);
  fit.random_walk = std::sqrt(levels.R);
  return fit;
}

Eigen::MatrixXd IntervalMeanCovariance(std::span<const double> t,
                                       const std::vector<LogInterval>& intervals,
                                       const std::vector<std::size_t>& used,
                                       double white_sigma, double random_walk) {
  if (!std::isfinite(white_sigma) || white_sigma < 0.0 || !std::isfinite(random_walk) ||
      random_walk < 0.0) {
    throw std::invalid_argument(
        "IntervalMeanCovariance: sigma and K must be finite and >= 0");
  }
  CheckIntervals(t, intervals, used);
  const auto n = static_cast<Eigen::Index>(used.size());
  const double k2 = random_walk * random_walk;
  Eigen::VectorXd mean_time(n);
  Eigen::MatrixXd C(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const LogInterval& in = intervals[used[static_cast<std::size_t>(i)]];
    const auto count = static_cast<double>(in.end - in.begin);
    double sum = 0.0, self = 0.0;  // sum_k t_k; sum_k (2 (N - k) - 1) t_(k)
    for (std::size_t k = in.begin; k < in.end; ++k) {
      const double tk = t[k] - t[0];
      sum += tk;
      self += (2.0 * static_cast<double>(in.end - k) - 1.0) * tk;
    }
    mean_time[i] = sum / count;
    C(i, i) = white_sigma * white_sigma / count + k2 * self / (count * count);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) C(i, j) = C(j, i) = k2 * mean_time[i];
  }
  return C;
}

}  // namespace mpcal::experiments
