// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The positions of a procedure as a technician sets them up, one row each in the
// order visited: the reference direction u in the sensor frame, the roll and pitch
// of a two-axis fixture that puts it there (estimators/design/fixture_pose.h), the
// cube face, edge or corner it is, and with a dwell the samples and the time.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

namespace mpcal::experiments {

struct FixtureTableOptions {
  int samples_per_position = 0;  // 0: no dwell columns
  double sample_rate_hz = 0.0;
  double remount_s = 0.0;  // between two positions, for the start times
  // Visits of each position (2: a turntable turning both ways, samples_per_position
  // each), reverse_s between them.
  int senses = 1;
  double reverse_s = 0.0;
};

// A Markdown table of `directions` in this order.
std::string FixtureTable(std::span<const Eigen::Vector3d> directions,
                         const FixtureTableOptions& options = {});

// The line that says how the angles are meant: "roll about x after pitch about y
// from level, z up: u = (...)".
std::string FixtureConvention();

}  // namespace mpcal::experiments
