// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Isolated glitches of a recorded log: a single row whose reading on one axis jumps
// far from both its neighbours while they agree with each other, as a dropped bit or
// a bus error writes (a 0, a rail code, a stray value). One such sample in a static
// interval moves its mean by (glitch - mean) / N and its variance by
// (glitch - mean)^2 / N: a 0 in a rest of raw counts at offset 32768 inflates the
// pooled noise tenfold. They are dropped, row and all, before anything reads the log.
//
// Row i of axis a (x = that column) is a glitch when, with m the median of its four
// neighbours x[i-2], x[i-1], x[i+1], x[i+2] and d the largest of their distances
// from m,
//
//   |x[i] - m| > kGlitchRatio max(d, s_a)                                    (G)
//
// s_a = 1.4826 MAD(x[j+1] - x[j]) / sqrt(2): the axis's white noise per sample,
// robust to motion and to the glitches themselves (half the steps of a log at rest
// and by hand are noise), and at least the axis's resolution (its smallest step that
// is not 0: a quantised axis quieter than half a count has a MAD of 0). Under white noise
// |x[i] - m| > 10 s_a has probability ~1e-23; a smooth motion moves x[i] with its
// neighbours (|x[i] - m| well within d). The first and last two rows are not tested (no
// neighbours on one side).

#include <cstddef>
#include <string>
#include <vector>

#include "experiments/logs/recorded_log.h"

namespace mpcal::experiments {

inline constexpr double kGlitchRatio = 10.0;

struct Glitch {
  int line = 0;             // the file line of the row
  double t_s = 0.0;         // its time
  std::size_t series = 0;   // which column spec
  int axis = 0;             // 0, 1, 2: x, y, z of that spec
  int column = 0;           // the file column
  double value = 0.0;       // as written
  double neighbours = 0.0;  // m of (G)
};

// Removes every row with a glitch on any axis of any series from log.t, log.series
// and log.line, and returns the glitches in row order (one per row: the first axis
// found).
std::vector<Glitch> DropGlitches(RecordedLog& log);

// "line 812 (t = 8.1 s): column 2 reads 0 where its neighbours read 32745: an
// isolated glitch, the row dropped" (the value and median m in the log's units).
std::string GlitchNote(const Glitch& glitch);

}  // namespace mpcal::experiments
