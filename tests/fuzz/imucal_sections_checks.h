// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What an imucal section list that ParseImucalSections accepts must give (shared by
// imucal_sections_fuzz and its replay test): the six faces and at most the three
// rotations, in the order of their starts, none overlapping, each of 2 samples at
// least; and as intervals of a log of 4096 rows (by row, and at a rate with a row
// dropped) either a ConfigError (a section beyond it) or six intervals of the log's
// times, each within it, start < end, in order.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/logs/imucal_sections.h"

namespace mpcal::experiments::fuzzing {

inline std::string FaceIntervalsProblem(const UserIntervalFile& file,
                                        const std::vector<double>& t) {
  if (file.intervals.size() != 6) return "not six face intervals";
  for (std::size_t k = 0; k < 6; ++k) {
    const UserInterval& i = file.intervals[k];
    if (!(i.start_s < i.end_s)) return "an interval that does not start before it ends";
    if (i.start_s < t.front() || i.end_s > t.back()) return "an interval beyond the log";
    if (k > 0 && !(i.start_s > file.intervals[k - 1].end_s))
      return "intervals not in order";
  }
  return "";
}

// "" when the list `text` (accepted) keeps those promises; else the broken one.
// Throws ConfigError when the list is refused.
inline std::string ImucalSectionsProblem(const std::string& text) {
  const std::vector<ImucalSection> sections = ParseImucalSections(text, "<fuzz>");
  if (Faces(sections).size() != 6 || sections.size() > 9) return "not six faces";
  for (std::size_t k = 0; k < sections.size(); ++k) {
    if (sections[k].end - sections[k].start < 2) return "a section under 2 samples";
    if (k > 0 && sections[k].start < sections[k - 1].end) return "overlapping sections";
  }
  constexpr double kRateHz = 204.8;
  std::vector<double> rows(4096), at_rate(4096);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    rows[k] = 0.01 * static_cast<double>(k);
    at_rate[k] = static_cast<double>(k + 7) / kRateHz;
  }
  at_rate.erase(at_rate.begin() + 100);
  for (const auto& [t, rate] :
       {std::pair<const std::vector<double>&, std::optional<double>>{rows, std::nullopt},
        {at_rate, kRateHz}}) {
    try {
      const std::string problem =
          FaceIntervalsProblem(FaceIntervals(sections, "<fuzz>", t, rate, "<log>"), t);
      if (!problem.empty()) return problem;
    } catch (const ConfigError&) {
      // A section beyond the log.
    }
  }
  return "";
}

}  // namespace mpcal::experiments::fuzzing
