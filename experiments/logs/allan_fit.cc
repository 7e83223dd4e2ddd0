// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/allan_fit.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace mpcal::experiments {
namespace {

constexpr int kTerms = 3;  // N^2, B^2, K^2
constexpr int kIterations = 8;
const double kFlickerFactor = 2.0 * std::numbers::ln2 / std::numbers::pi;

// The row of (F) at tau: the coefficients of N^2, B^2, K^2.
Eigen::Vector3d Row(double tau) { return {1.0 / tau, kFlickerFactor, tau / 3.0}; }

struct SubsetFit {
  Eigen::Vector3d theta = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double residual = std::numeric_limits<double>::infinity();
  int mask = 0;
};

// Weighted least squares with the terms of `mask` only.
SubsetFit FitSubset(std::span<const AllanPoint> points, const std::vector<double>& w,
                    int mask) {
  std::vector<int> cols;
  for (int j = 0; j < kTerms; ++j) {
    if (mask & (1 << j)) cols.push_back(j);
  }
  const auto p = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(p);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d row = Row(points[i].tau_s);
    const double avar = points[i].deviation * points[i].deviation;
    for (Eigen::Index a = 0; a < p; ++a) {
      rhs[a] += w[i] * row[cols[a]] * avar;
      for (Eigen::Index b = 0; b < p; ++b) {
        normal(a, b) += w[i] * row[cols[a]] * row[cols[b]];
      }
    }
  }
  SubsetFit fit;
  fit.mask = mask;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return fit;
  const Eigen::VectorXd x = ldlt.solve(rhs);
  const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  for (Eigen::Index a = 0; a < p; ++a) {
    if (!(x[a] >= 0.0)) return fit;  // infeasible: a negative variance
    fit.theta[cols[a]] = x[a];
    for (Eigen::Index b = 0; b < p; ++b) fit.covariance(cols[a], cols[b]) = inverse(a, b);
  }
  fit.residual = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double r =
        points[i].deviation * points[i].deviation - Row(points[i].tau_s).dot(fit.theta);
    fit.residual += w[i] * r * r;
  }
  return fit;
}

SubsetFit BestFit(std::span<const AllanPoint> points, const std::vector<double>& w) {
  SubsetFit best;
  for (int mask = 1; mask < (1 << kTerms); ++mask) {
    const SubsetFit fit = FitSubset(points, w, mask);
    if (fit.residual < best.residual) best = fit;
  }
  return best;
}

// The EDF of point i by the term of (F) that dominates there.
double EdfAt(const AllanPoint& point, std::int64_t n, const Eigen::Vector3d& theta) {
  const Eigen::Vector3d parts = Row(point.tau_s).cwiseProduct(theta);
  Eigen::Index dominant = 0;
  parts.maxCoeff(&dominant);
  const AllanNoise noise = dominant == 0   ? AllanNoise::kWhiteFm
                           : dominant == 1 ? AllanNoise::kFlickerFm
                                           : AllanNoise::kRandomWalkFm;
  return AllanEdf(n, point.m, noise);
}

NoiseCoefficient Coefficient(const SubsetFit& fit, int j) {
  NoiseCoefficient c;
  c.fitted = (fit.mask & (1 << j)) != 0;
  if (!c.fitted) return c;
  const double square = fit.theta[j];
  c.value = std::sqrt(square);
  const double sd_square = std::sqrt(fit.covariance(j, j));
  c.sigma = c.value > 0.0 ? sd_square / (2.0 * c.value) : std::sqrt(sd_square);
  return c;
}

}  // namespace

AllanNoiseFit FitAllanNoise(std::span<const AllanPoint> all, std::int64_t n) {
  if (all.size() < 2) {
    throw std::invalid_argument("FitAllanNoise: points.size() = " +
                                std::to_string(all.size()) + ": needs 2 at least");
  }
  std::vector<AllanPoint> points;  // those of a variance > 0
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!std::isfinite(all[i].deviation) || all[i].deviation < 0.0) {
      throw std::invalid_argument("FitAllanNoise: points[" + std::to_string(i) +
                                  "].deviation must be finite and >= 0");
    }
    if (all[i].deviation > 0.0) points.push_back(all[i]);
  }
  if (points.size() < 2) return {};
  std::vector<double> w(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double avar = points[i].deviation * points[i].deviation;
    w[i] = points[i].edf / (2.0 * avar * avar);  // from the estimate, to start
  }
  SubsetFit fit = BestFit(points, w);
  for (int iteration = 0; iteration < kIterations && fit.mask != 0; ++iteration) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double estimate = points[i].deviation * points[i].deviation;
      const double fitted = Row(points[i].tau_s).dot(fit.theta);
      const double model = fitted > 0.0 ? fitted : estimate;
      w[i] = EdfAt(points[i], n, fit.theta) / (2.0 * model * model);
    }
    fit = BestFit(points, w);
  }
  return {.white = Coefficient(fit, 0),
          .instability = Coefficient(fit, 1),
          .random_walk = Coefficient(fit, 2)};
}

}  // namespace mpcal::experiments
