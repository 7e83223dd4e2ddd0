// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/design/fixture_pose.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpcal::estimators {
namespace {

// Components within this of 0 or of each other count as equal: unit vectors read
// from a CSV carry ~1e-16 rounding, a typed one ~1e-10 at worst.
constexpr double kSame = 1e-9;

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));  // accurate near 0 and pi
}

}  // namespace

FixtureAngles FixtureAnglesOf(const Eigen::Vector3d& u) {
  const double norm = u.norm();
  if (!std::isfinite(norm) || norm == 0.0) {
    throw std::invalid_argument("FixtureAnglesOf: direction must be finite and non-zero");
  }
  const Eigen::Vector3d v = u / norm;
  const double horizontal = std::hypot(v.y(), v.z());  // cos(pitch) >= 0
  FixtureAngles angles;
  angles.pitch_rad = std::atan2(-v.x(), horizontal);
  angles.roll_rad = horizontal < kSame ? 0.0 : std::atan2(v.y(), v.z());
  return angles;
}

Eigen::Vector3d ReferenceDirectionOf(const FixtureAngles& angles) {
  const double c = std::cos(angles.pitch_rad);
  return {-std::sin(angles.pitch_rad), std::sin(angles.roll_rad) * c,
          std::cos(angles.roll_rad) * c};
}

std::string CubeFeatureName(const Eigen::Vector3d& u) {
  const Eigen::Vector3d v = u.normalized();
  double magnitude = 0.0;
  int nonzero = 0;
  std::string signs;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(v[axis]) < kSame) continue;
    if (nonzero > 0 && std::abs(std::abs(v[axis]) - magnitude) > kSame) return "";
    magnitude = std::abs(v[axis]);
    ++nonzero;
    signs += (v[axis] > 0.0 ? "+" : "-");
    signs += static_cast<char>('x' + axis);
  }
  static constexpr const char* kFeature[] = {"", "face ", "edge ", "corner "};
  return nonzero == 0 ? "" : kFeature[nonzero] + signs;
}

std::vector<int> NearestNeighbourOrder(std::span<const Eigen::Vector3d> directions) {
  const int n = static_cast<int>(directions.size());
  std::vector<int> order;
  if (n == 0) return order;
  std::vector<bool> visited(directions.size(), false);
  int current = 0;
  for (int k = 1; k < n; ++k) {
    if (directions[k].normalized().z() > directions[current].normalized().z())
      current = k;
  }
  while (true) {
    order.push_back(current);
    visited[current] = true;
    int next = -1;
    double nearest = 0.0;
    for (int k = 0; k < n; ++k) {
      if (visited[k]) continue;
      const double angle = AngleBetween(directions[current], directions[k]);
      if (next < 0 || angle < nearest) {
        next = k;
        nearest = angle;
      }
    }
    if (next < 0) return order;
    current = next;
  }
}

double TotalTurnRad(std::span<const Eigen::Vector3d> directions,
                    std::span<const int> order) {
  double total = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k) {
    total += AngleBetween(directions[order[k - 1]], directions[order[k]]);
  }
  return total;
}

}  // namespace mpcal::estimators
