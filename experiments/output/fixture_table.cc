// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/output/fixture_table.h"

#include <cmath>
#include <sstream>

#include "estimators/base/number_format.h"
#include "estimators/base/units.h"
#include "estimators/design/fixture_pose.h"

namespace mpcal::experiments {
namespace {

// Angles to 0.01 deg (what a fixture's scale shows), components to 1e-4.
std::string Fixed(double value, int decimals) {
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(decimals);
  text << (std::abs(value) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : value);
  return text.str();
}

}  // namespace

std::string FixtureConvention() {
  return "Fixture angles: from level (z up), pitch about the sensor's y axis, then roll "
         "about its x axis; the reference (gravity up, or the turntable's axis) is then "
         "along u = (-sin pitch, sin roll cos pitch, cos roll cos pitch) in the sensor "
         "frame. At pitch +-90 deg roll is free (given as 0).";
}

std::string FixtureTable(std::span<const Eigen::Vector3d> directions,
                         const FixtureTableOptions& options) {
  const bool dwell = options.samples_per_position > 0;
  std::ostringstream text;
  text << "| # | u_x | u_y | u_z | roll [deg] | pitch [deg] | cube |"
       << (dwell ? " samples | dwell [s] | starts at [s] |" : "") << "\n"
       << "|---|---|---|---|---|---|---|" << (dwell ? "---|---|---|" : "") << "\n";
  const double dwell_s =
      dwell ? options.senses * options.samples_per_position / options.sample_rate_hz +
                  (options.senses - 1) * options.reverse_s
            : 0.0;
  const std::string samples =
      (options.senses > 1 ? std::to_string(options.senses) + " x " : "") +
      std::to_string(options.samples_per_position);
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const Eigen::Vector3d u = directions[k].normalized();
    const estimators::FixtureAngles a = estimators::FixtureAnglesOf(u);
    const std::string cube = estimators::CubeFeatureName(u);
    text << "| " << k + 1 << " | " << Fixed(u.x(), 4) << " | " << Fixed(u.y(), 4) << " | "
         << Fixed(u.z(), 4) << " | " << Fixed(RadToDeg(a.roll_rad), 2) << " | "
         << Fixed(RadToDeg(a.pitch_rad), 2) << " | " << (cube.empty() ? "-" : cube)
         << " |";
    if (dwell) {
      const double start_s = static_cast<double>(k) * (dwell_s + options.remount_s);
      text << " " << samples << " | " << ReadableNumber(dwell_s) << " | "
           << ReadableNumber(start_s) << " |";
    }
    text << "\n";
  }
  return text.str();
}

}  // namespace mpcal::experiments
