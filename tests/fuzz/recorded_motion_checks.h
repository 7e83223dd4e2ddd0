// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What recorded_motion_fuzz does with one input, shared with the test that replays its
// corpus and regressions (tests/experiments/logs/recorded_motion_fuzz_inputs_test.cc), so
// both run the same code on the same bytes: the motion CSV of a study's log.motion
// (sim/recorded_motion.h, std::invalid_argument for a bad file); what it returns
// must keep the header's promises.

#include <cmath>
#include <string>

#include "sim/recorded_motion.h"

namespace mpcal::sim::fuzzing {

inline constexpr char kFuzzSource[] = "<fuzz>";

// "" when `m` keeps the promises of recorded_motion.h: named by its source; one
// specific force and one rate per time, all finite; the times strictly increasing;
// at least 2 rests, in order, not touching, each a maximal run of rows of rate
// exactly 0, and no row of rate 0 outside them.
inline std::string RecordedMotionProblem(const RecordedMotion& m) {
  if (m.name != kFuzzSource) return "a motion not named by its source";
  const std::size_t n = m.t.size();
  if (m.specific_force_mps2.size() != n || m.rate_radps.size() != n) {
    return "series of different lengths";
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(m.t[k]) || !m.specific_force_mps2[k].allFinite() ||
        !m.rate_radps[k].allFinite()) {
      return "a value not finite";
    }
    if (k > 0 && !(m.t[k] > m.t[k - 1])) return "times that do not increase";
  }
  if (m.rests.size() < 2) return "fewer than 2 rests";
  std::size_t in_rests = 0;
  for (std::size_t r = 0; r < m.rests.size(); ++r) {
    const estimators::SampleRange& rest = m.rests[r];
    if (!(rest.begin < rest.end) || rest.end > n) return "a rest out of range";
    if (r > 0 && !(rest.begin > m.rests[r - 1].end)) return "rests that touch";
    for (std::size_t k = rest.begin; k < rest.end; ++k) {
      if (!m.rate_radps[k].isZero(0.0)) return "a rest row that moves";
    }
    in_rests += rest.end - rest.begin;
  }
  std::size_t still = 0;
  for (const Eigen::Vector3d& w : m.rate_radps) still += w.isZero(0.0) ? 1 : 0;
  if (still != in_rests) return "a row of rate 0 outside the rests";
  return "";
}

}  // namespace mpcal::sim::fuzzing
