// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What positions_intervals_csv_fuzz does with one input, shared with the test that
// replays its corpus and regressions
// (tests/experiments/logs/positions_intervals_csv_fuzz_inputs_test.cc), so both run the
// same code on the same bytes. Every input goes to both small CSV readers of files a
// user writes by hand: the positions CSV (sim/position_set.h, std::invalid_argument
// for a bad file) and the user-intervals CSV (experiments/logs/user_intervals.h,
// ConfigError); what either returns must keep its header's promises.

#include <cmath>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "estimators/model/unit_vector.h"
#include "experiments/logs/user_intervals.h"
#include "sim/position_set.h"

namespace mpcal::experiments::fuzzing {

inline constexpr char kFuzzSource[] = "<fuzz>";

// "" when `set` keeps the promises of position_set.h: at least one direction, each a
// unit vector; no samples, or one count >= 1 per direction; named by its source.
inline std::string PositionSetProblem(const sim::PositionSet& set) {
  if (set.directions.empty()) return "no directions";
  if (set.name != kFuzzSource) return "a set not named by its source";
  for (const Eigen::Vector3d& u : set.directions) {
    if (!estimators::IsUnitVector(u)) return "a direction that is not a unit vector";
  }
  if (!set.samples.empty() && set.samples.size() != set.directions.size()) {
    return "samples not one per direction";
  }
  for (const int n : set.samples) {
    if (n < 1) return "a sample count < 1";
  }
  return "";
}

// "" when `intervals` keep the promises of user_intervals.h: at least one; each finite,
// starting before it ends; each starting after the one above ends (in order, not
// overlapping), on a later line.
inline std::string UserIntervalsProblem(const std::vector<UserInterval>& intervals) {
  if (intervals.empty()) return "no intervals";
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const UserInterval& u = intervals[k];
    if (!std::isfinite(u.start_s) || !std::isfinite(u.end_s)) return "a bound not finite";
    if (!(u.start_s < u.end_s)) return "an interval that does not start before it ends";
    if (u.line < 1) return "a line number < 1";
    if (k == 0) continue;
    const UserInterval& above = intervals[k - 1];
    if (!(u.start_s > above.end_s)) return "intervals out of order or overlapping";
    if (!(u.line > above.line)) return "line numbers not increasing";
  }
  return "";
}

}  // namespace mpcal::experiments::fuzzing
