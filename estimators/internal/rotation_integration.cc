// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/rotation_integration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mpcal::estimators {

std::vector<MidpointStencil> MidpointStencils(std::span<const double> t) {
  if (t.size() < 2) {
    throw std::invalid_argument("MidpointStencils: " + std::to_string(t.size()) +
                                " sample times, need at least 2");
  }
  const int m = static_cast<int>(t.size()) - 1;
  std::vector<MidpointStencil> stencils(static_cast<std::size_t>(m));
  for (int j = 0; j < m; ++j) {
    if (!(t[j + 1] > t[j])) {
      throw std::invalid_argument("MidpointStencils: time " + std::to_string(j + 1) +
                                  " does not follow time " + std::to_string(j));
    }
    MidpointStencil& s = stencils[static_cast<std::size_t>(j)];
    s.size = std::min(4, m + 1);
    s.first = std::clamp(j - 1, 0, m + 1 - s.size);
    // Lagrange weights at the midpoint, times taken from t_j for their rounding.
    const double x = 0.5 * (t[j + 1] - t[j]);
    for (int i = 0; i < s.size; ++i) {
      double c = 1.0;
      const double ti = t[s.first + i] - t[j];
      for (int k = 0; k < s.size; ++k) {
        if (k == i) continue;
        const double tk = t[s.first + k] - t[j];
        c *= (x - tk) / (ti - tk);
      }
      s.weight[i] = c;  // (MID)
    }
  }
  return stencils;
}

std::vector<Eigen::Vector3d> MidpointValues(std::span<const MidpointStencil> stencils,
                                            std::span<const Eigen::Vector3d> w) {
  std::vector<Eigen::Vector3d> values(stencils.size());
  for (std::size_t j = 0; j < stencils.size(); ++j) {
    const MidpointStencil& s = stencils[j];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < s.size; ++i) sum += s.weight[i] * w[s.first + i];  // (MID)
    values[j] = sum;
  }
  return values;
}

std::vector<Eigen::Quaterniond> IntegrateRotationPath(
    std::span<const double> t, std::span<const Eigen::Vector3d> sample,
    std::span<const Eigen::Vector3d> midpoint) {
  using rotation_integration_detail::ToQuaternion;
  std::vector<Eigen::Quaterniond> path;
  path.reserve(t.size());
  Eigen::Vector4d q(1, 0, 0, 0);
  path.push_back(ToQuaternion(q));
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    const rotation_integration_detail::StepStages stages =
        rotation_integration_detail::StagesFromOne(t[j + 1] - t[j], sample[j],
                                                   midpoint[j], sample[j + 1]);
    q = rotation_integration_detail::Multiply(q, stages.p);  // (RK4)
    path.push_back(ToQuaternion(q.normalized()));
  }
  return path;
}

Eigen::Quaterniond IntegrateRotation(std::span<const double> t,
                                     std::span<const Eigen::Vector3d> sample,
                                     std::span<const Eigen::Vector3d> midpoint) {
  return IntegrateRotationPath(t, sample, midpoint).back();
}

std::vector<double> SampleWeights(std::span<const double> t,
                                  std::span<const MidpointStencil> stencils) {
  std::vector<double> a(t.size(), 0.0);
  for (std::size_t j = 0; j + 1 < t.size(); ++j) {
    const double h = t[j + 1] - t[j];
    a[j] += h / 6.0;
    a[j + 1] += h / 6.0;
    const MidpointStencil& s = stencils[j];
    for (int i = 0; i < s.size; ++i) a[s.first + i] += (4.0 * h / 6.0) * s.weight[i];
  }
  return a;
}

namespace rotation_integration_detail {

StepTangent StepTangentOf(const Eigen::Vector4d& q, const Eigen::Vector4d& next, double h,
                          const Eigen::Vector3d& wm, const Eigen::Vector3d& w1,
                          const StepStages& stages) {
  const Eigen::Vector4d one(1, 0, 0, 0);
  const Eigen::Vector4d mid = Pure(wm), end = Pure(w1);
  const double wm2 = wm.squaredNorm();
  const Eigen::Vector4d x =
      (0.5 - h * h * wm2 / 16.0) * one + 0.25 * h * mid - (h * h * h * wm2 / 64.0) * end;
  const Eigen::Vector4d y1 =
      one + 0.25 * h * mid + (h * h / 16.0) * MultiplyPure(mid, w1);
  const Eigen::Vector4d y2 = one + 0.25 * h * end;
  const Eigen::Vector4d inverse =
      Eigen::Vector4d(next[0], -next[1], -next[2], -next[3]) / next.squaredNorm();
  StepTangent s;  // (TAN), the factors h/6 and h/12 on the right (Sandwich is linear)
  s.start = Sandwich(q, (h / 6.0) * Multiply(x, inverse));
  s.end = Sandwich(Multiply(q, stages.q4), (h / 12.0) * inverse);
  s.midpoint = Sandwich(Multiply(q, stages.q2), (h / 6.0) * Multiply(y1, inverse)) +
               Sandwich(Multiply(q, stages.q3), (h / 6.0) * Multiply(y2, inverse));
  return s;
}

Eigen::Quaterniond ToQuaternion(const Eigen::Vector4d& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

}  // namespace rotation_integration_detail

}  // namespace mpcal::estimators
