// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/gyro/stream_offset.h"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpcal::estimators {
namespace {

// The scan's step [s]: a hand's move turns over a second or more, so S_m(d) falls
// into its minimum over a good part of that, and the scan only has to land within
// it (at least a period apart, for a log slower than 40 Hz).
constexpr double kScanStep_s = 0.025;
// Gauss-Newton steps from the scan's best, and the step below which it stops [s].
constexpr int kMaxNewtonSteps = 20;
constexpr int kMaxHalvings = 8;
constexpr double kStepTolerance_s = 1e-7;

// g(t_k + d) and the slope of its piece, walking `j` (the piece's left sample) from
// its last place: the k of one motion come in order, so each read moves j a little.
struct RateReader {
  std::span<const double> t;
  std::span<const Eigen::Vector3d> rate;
  std::size_t j = 0;

  void At(double time, Eigen::Vector3d& value, Eigen::Vector3d& slope) {
    const std::size_t last = t.size() - 1;
    if (time <= t.front()) {
      value = rate.front(), slope.setZero();
      return;
    }
    if (time >= t[last]) {
      value = rate[last], slope.setZero();
      return;
    }
    while (j > 0 && t[j] > time) --j;
    while (j + 1 < last && t[j + 1] <= time) ++j;
    const double h = t[j + 1] - t[j];
    slope = (rate[j + 1] - rate[j]) / h;
    value = rate[j] + (time - t[j]) * slope;
  }
};

// One motion's samples k (each with k - 1 and k + 1 in the log): u_k and u'_k of (O),
// with the time u'_k belongs to, the middle of t_{k-1} and t_{k+1} (t_k itself is off
// it by the timestamps' jitter, up to a tenth of a period in a lab log).
struct MotionSamples {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> u, du;
};

MotionSamples Directions(std::span<const double> t, std::span<const Eigen::Vector3d> f,
                         std::size_t first, std::size_t last) {
  MotionSamples m;
  for (std::size_t k = std::max<std::size_t>(first, 1); k <= last && k + 1 < t.size();
       ++k) {
    const Eigen::Vector3d before = f[k - 1].normalized(), after = f[k + 1].normalized();
    m.t.push_back(0.5 * (t[k - 1] + t[k + 1]));  // where the difference is central
    m.u.push_back(f[k].normalized());
    m.du.push_back((after - before) / (t[k + 1] - t[k - 1]));
  }
  return m;
}

struct Fit {
  double cost = 0.0;         // S_m(d) of (O)
  double gradient = 0.0;     // sum_k J_k^T r_k
  double information = 0.0;  // sum_k |J_k|^2
};

Fit Evaluate(const MotionSamples& m, RateReader& g, double d) {
  Fit fit;
  Eigen::Vector3d value, slope;
  for (std::size_t k = 0; k < m.t.size(); ++k) {
    g.At(m.t[k] + d, value, slope);
    const Eigen::Vector3d r = m.du[k] - m.u[k].cross(value);  // (O)
    const Eigen::Vector3d jacobian = -m.u[k].cross(slope);
    fit.cost += r.squaredNorm();
    fit.gradient += jacobian.dot(r);
    fit.information += jacobian.squaredNorm();
  }
  return fit;
}

// The d of least S_m on the grid center + s step, |s step| <= reach, within the
// search's limit.
double Scan(const MotionSamples& m, RateReader& g, double center, double step,
            double reach, double max_offset_s) {
  const int steps = static_cast<int>(std::floor(reach / step));
  double best = center, best_cost = Evaluate(m, g, center).cost;
  for (int s = -steps; s <= steps; ++s) {
    const double d = center + s * step;
    if (std::abs(d) > max_offset_s) continue;
    const double cost = Evaluate(m, g, d).cost;
    if (cost < best_cost) best_cost = cost, best = d;
  }
  return best;
}

struct MotionOffset {
  double d = 0.0, weight = 0.0;
};

// d_m of (O) and its weight w_m; nullopt for a motion without information.
std::optional<MotionOffset> FitMotion(const MotionSamples& m, RateReader& g,
                                      double period, double max_offset_s) {
  if (m.t.size() < 3) return std::nullopt;
  const double coarse = std::max(kScanStep_s, period);
  double d = Scan(m, g, 0.0, coarse, max_offset_s, max_offset_s);
  d = Scan(m, g, d, period, coarse, max_offset_s);
  Fit fit = Evaluate(m, g, d);
  for (int i = 0; i < kMaxNewtonSteps && fit.information > 0.0; ++i) {
    // The Gauss-Newton step, halved until S_m falls: the slope of g jumps at each
    // sample, so a full step can overshoot.
    double step = std::clamp(-fit.gradient / fit.information, -period, period);
    Fit next = fit;
    double tried = d;
    for (int halving = 0; halving < kMaxHalvings; ++halving, step *= 0.5) {
      tried = std::clamp(d + step, -max_offset_s, max_offset_s);
      next = Evaluate(m, g, tried);
      if (next.cost < fit.cost) break;
    }
    if (!(next.cost < fit.cost)) break;
    d = tried, fit = next;
    if (std::abs(step) < kStepTolerance_s) break;
  }
  const double dof = 3.0 * static_cast<double>(m.t.size()) - 1.0;
  const double residual_variance = fit.cost / dof;
  if (!(fit.information > 0.0) || !(residual_variance > 0.0)) return std::nullopt;
  return MotionOffset{d, fit.information / residual_variance};
}

// (D) over the motions' offsets.
std::optional<StreamOffset> Combine(const std::vector<MotionOffset>& offsets) {
  const int n = static_cast<int>(offsets.size());
  if (n < 2) return std::nullopt;
  double weights = 0.0, weighted = 0.0;
  for (const MotionOffset& o : offsets) weights += o.weight, weighted += o.weight * o.d;
  const double mean = weighted / weights;
  double scatter = 0.0;
  for (const MotionOffset& o : offsets) scatter += o.weight * (o.d - mean) * (o.d - mean);
  const double sd = std::sqrt(scatter / ((n - 1) * weights));  // (D)
  const boost::math::students_t t(n - 1);
  return StreamOffset{.offset_s = mean,
                      .sd_s = sd,
                      .half_interval_s = boost::math::quantile(t, 0.975) * sd,
                      .motions = n};
}

}  // namespace

std::optional<StreamOffset> EstimateStreamOffset(
    std::span<const double> t, std::span<const Eigen::Vector3d> specific_force,
    std::span<const Eigen::Vector3d> rate, std::span<const SampleRange> rests,
    const std::vector<bool>& motion_used, double max_offset_s) {
  if (specific_force.size() != t.size() || rate.size() != t.size()) {
    throw std::invalid_argument("EstimateStreamOffset: " + std::to_string(t.size()) +
                                " times, " + std::to_string(specific_force.size()) +
                                " accelerometer and " + std::to_string(rate.size()) +
                                " gyroscope samples");
  }
  if (rests.size() < 2 || motion_used.size() != rests.size() - 1) {
    throw std::invalid_argument(
        "EstimateStreamOffset: " + std::to_string(motion_used.size()) +
        " motion flags for " + std::to_string(rests.size()) + " rests");
  }
  if (!(max_offset_s > 0.0) || !std::isfinite(max_offset_s)) {
    throw std::invalid_argument("EstimateStreamOffset: max_offset_s " +
                                std::to_string(max_offset_s));
  }
  const double period = MedianPeriod(t);
  RateReader g{.t = t, .rate = rate, .j = 0};
  std::vector<MotionOffset> offsets;
  for (std::size_t m = 0; m + 1 < rests.size(); ++m) {
    if (!motion_used[m]) continue;
    // The motion's samples and the two rest samples that bound it.
    const MotionSamples samples =
        Directions(t, specific_force, rests[m].end - 1, rests[m + 1].begin);
    g.j = rests[m].end - 1;
    if (const std::optional<MotionOffset> o =
            FitMotion(samples, g, period, max_offset_s)) {
      offsets.push_back(*o);
    }
  }
  return Combine(offsets);
}

double MedianPeriod(std::span<const double> t) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < t.size(); ++k) steps.push_back(t[k] - t[k - 1]);
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

std::vector<Eigen::Vector3d> ShiftedRate(std::span<const double> t,
                                         std::span<const Eigen::Vector3d> rate,
                                         double offset_s) {
  RateReader g{.t = t, .rate = rate, .j = 0};
  std::vector<Eigen::Vector3d> shifted(t.size());
  Eigen::Vector3d slope;
  for (std::size_t k = 0; k < t.size(); ++k) g.At(t[k] + offset_s, shifted[k], slope);
  return shifted;
}

}  // namespace mpcal::estimators
