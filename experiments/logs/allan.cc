// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/allan.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"

namespace mpcal::experiments {
namespace {

[[noreturn]] void Reject(const std::string& field, const std::string& value,
                         const char* constraint) {
  throw std::invalid_argument("OverlappingAllanDeviation: " + field + " = " + value +
                              ": " + constraint);
}

// X_0 = 0, X_j = sum_{k<j} (y_k - mean): the running sums of (A), accumulated with
// Neumaier's compensation so that X_j is within an ulp or so of the exact sum.
std::vector<double> RunningSums(std::span<const double> y) {
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  std::vector<double> x(y.size() + 1);
  double sum = 0.0, compensation = 0.0;
  x[0] = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double v = y[k] - mean;
    const double t = sum + v;
    compensation += std::abs(sum) >= std::abs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
    x[k + 1] = sum + compensation;
  }
  return x;
}

// (A) from the running sums.
double AllanVariance(const std::vector<double>& x, std::int64_t m) {
  const std::int64_t n = static_cast<std::int64_t>(x.size()) - 1;
  const std::int64_t terms = n - 2 * m + 1;
  double partial[4] = {0.0, 0.0, 0.0, 0.0};
  for (std::int64_t j = 0; j < terms; ++j) {
    const double d = (x[j + 2 * m] - x[j + m]) - (x[j + m] - x[j]);
    partial[j & 3] += d * d;
  }
  const double sum = (partial[0] + partial[1]) + (partial[2] + partial[3]);
  const double md = static_cast<double>(m);
  return sum / (2.0 * md * md * static_cast<double>(terms));  // (A)
}

}  // namespace

std::vector<std::int64_t> OctaveClusterSizes(std::int64_t n) {
  std::vector<std::int64_t> m;
  for (std::int64_t size = 1; size <= n / 2; size *= 2) m.push_back(size);
  return m;
}

double AllanEdf(std::int64_t n, std::int64_t m, AllanNoise noise) {
  if (n < 2 || m < 1 || m > n / 2) {
    throw std::invalid_argument("AllanEdf: n = " + std::to_string(n) + ", m = " +
                                std::to_string(m) + ": needs n >= 2 and 1 <= m <= n/2");
  }
  if (n - 2 * m + 1 == 1) return 1.0;            // one term: exactly chi^2_1
  const double nx = static_cast<double>(n + 1);  // phase points
  const double md = static_cast<double>(m);
  double edf = 1.0;
  switch (noise) {
    case AllanNoise::kWhiteFm:
      edf = (3.0 * (nx - 1.0) / (2.0 * md) - 2.0 * (nx - 2.0) / nx) * 4.0 * md * md /
            (4.0 * md * md + 5.0);
      break;
    case AllanNoise::kFlickerFm:
      edf = m == 1 ? 2.0 * (nx - 2.0) * (nx - 2.0) / (2.3 * nx - 4.9)
                   : 5.0 * nx * nx / (4.0 * md * (nx + 3.0 * md));
      break;
    case AllanNoise::kRandomWalkFm:
      edf = (nx - 2.0) / (md * (nx - 3.0) * (nx - 3.0)) *
            ((nx - 1.0) * (nx - 1.0) - 3.0 * md * (nx - 1.0) + 4.0 * md * md);
      break;
  }
  return std::isfinite(edf) ? std::max(edf, 1.0) : 1.0;
}

std::vector<AllanPoint> OverlappingAllanDeviation(std::span<const double> y,
                                                  const AllanOptions& options) {
  if (!std::isfinite(options.sample_rate_hz) || options.sample_rate_hz <= 0.0) {
    Reject("sample_rate_hz", NumberText(options.sample_rate_hz), "must be > 0");
  }
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    Reject("confidence", NumberText(options.confidence), "must be in (0, 1)");
  }
  const auto n = static_cast<std::int64_t>(y.size());
  if (n < 2) Reject("y.size()", std::to_string(n), "needs at least 2 samples");
  for (std::size_t k = 0; k < y.size(); ++k) {
    if (!std::isfinite(y[k])) {
      Reject("y[" + std::to_string(k) + "]", NumberText(y[k]), "must be finite");
    }
  }
  const std::vector<std::int64_t> sizes =
      options.cluster_sizes.empty() ? OctaveClusterSizes(n) : options.cluster_sizes;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] < 1 || sizes[i] > n / 2) {
      Reject("cluster_sizes[" + std::to_string(i) + "]", std::to_string(sizes[i]),
             ("must be in [1, N/2] = [1, " + std::to_string(n / 2) + "]").c_str());
    }
  }
  const std::vector<double> x = RunningSums(y);
  const double tail = (1.0 - options.confidence) / 2.0;
  std::vector<AllanPoint> points;
  points.reserve(sizes.size());
  for (std::int64_t m : sizes) {
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) / options.sample_rate_hz;
    const double avar = AllanVariance(x, m);
    p.deviation = std::sqrt(avar);
    p.terms = n - 2 * m + 1;
    p.edf = AllanEdf(n, m, options.edf_noise);
    const boost::math::chi_squared chi2(p.edf);
    p.lower = std::sqrt(p.edf * avar / boost::math::quantile(chi2, 1.0 - tail));  // (CI)
    p.upper = std::sqrt(p.edf * avar / boost::math::quantile(chi2, tail));
    points.push_back(p);
  }
  return points;
}

}  // namespace mpcal::experiments
