// SPDX-License-Identifier: BSD-3-Clause
#include "sim/recorded_motion.h"

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/digest.h"
#include "estimators/base/number_text.h"
#include "estimators/base/text_file.h"
#include "estimators/gyro/motion_rotation.h"

namespace mpcal::sim {
namespace {

constexpr std::array<std::string_view, 7> kColumns = {
    "t_s", "f_x_mps2", "f_y_mps2", "f_z_mps2", "w_x_radps", "w_y_radps", "w_z_radps"};
constexpr std::string_view kHeader =
    "t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps";

std::string_view Trimmed(std::string_view s) {
  const std::size_t first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// The seven values of one row; `where` names the file and line.
std::array<double, 7> ReadRow(std::string_view line, const std::string& where) {
  std::array<double, 7> values{};
  std::size_t k = 0;
  for (std::size_t start = 0;; ++k) {
    const std::size_t comma = line.find(',', start);
    if (k == kColumns.size()) {
      throw std::invalid_argument(where + ": more than 7 fields; expected " +
                                  std::string(kHeader));
    }
    const std::string_view field = Trimmed(line.substr(start, comma - start));
    const DecimalNumber number = ParseDecimal(field);
    const std::string column = "column " + std::string(kColumns[k]);
    if (!number.value) {
      throw std::invalid_argument(where + ": " + column + ": '" + std::string(field) +
                                  "' " + number.problem);
    }
    values[k] = *number.value;
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (k + 1 < kColumns.size()) {
    throw std::invalid_argument(where + ": " + std::to_string(k + 1) +
                                " fields; expected 7: " + std::string(kHeader));
  }
  return values;
}

// The runs of rows whose rate is exactly zero.
std::vector<estimators::SampleRange> RestsOf(const std::vector<Eigen::Vector3d>& rate) {
  std::vector<estimators::SampleRange> rests;
  for (std::size_t k = 0; k < rate.size(); ++k) {
    if (!rate[k].isZero(0.0)) continue;
    if (!rests.empty() && rests.back().end == k) {
      rests.back().end = k + 1;
    } else {
      rests.push_back({k, k + 1});
    }
  }
  return rests;
}

void AddRow(const std::array<double, 7>& v, const std::string& where,
            RecordedMotion& motion) {
  if (motion.t.size() == kMaxMotionRows) {
    throw std::invalid_argument(where + ": more than " + std::to_string(kMaxMotionRows) +
                                " rows, the most a motion file may have");
  }
  if (!motion.t.empty() && !(v[0] > motion.t.back())) {
    throw std::invalid_argument(
        where + ": column t_s: " + NumberText(v[0]) + " is not after the time above, " +
        NumberText(motion.t.back()) + " (the times must increase strictly)");
  }
  motion.t.push_back(v[0]);
  motion.specific_force_mps2.emplace_back(v[1], v[2], v[3]);
  motion.rate_radps.emplace_back(v[4], v[5], v[6]);
}

Eigen::Vector3d MeanDirection(std::span<const Eigen::Vector3d> x) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : x) sum += v;
  return sum.normalized();
}

}  // namespace

void CloseRests(RecordedMotion& motion, double gravity_mps2) {
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) {
    throw std::invalid_argument("CloseRests: gravity_mps2 = " + NumberText(gravity_mps2) +
                                ": must be finite and > 0");
  }
  const std::vector<estimators::SampleRange>& rests = motion.rests;
  if (rests.empty()) throw std::invalid_argument("CloseRests: a motion without rests");
  Eigen::Vector3d up = MeanDirection(
      std::span(motion.specific_force_mps2)
          .subspan(rests.front().begin, rests.front().end - rests.front().begin));
  for (std::size_t r = 0; r < rests.size(); ++r) {
    for (std::size_t k = rests[r].begin; k < rests[r].end; ++k) {
      motion.specific_force_mps2[k] = gravity_mps2 * up;
      motion.rate_radps[k] = Eigen::Vector3d::Zero();
    }
    if (r + 1 == rests.size()) break;
    // The rows from this rest's last to the next one's first (rate 0 at both).
    const std::size_t first = rests[r].end - 1, next = rests[r + 1].begin;
    motion.rate_radps[next] = Eigen::Vector3d::Zero();
    const std::size_t n = next - first + 1;
    const Eigen::Quaterniond q =
        estimators::MotionRotation(std::span(motion.t).subspan(first, n),
                                   std::span(motion.rate_radps).subspan(first, n));
    up = (q.toRotationMatrix().transpose() * up).normalized();  // R(Q)^T u
  }
}

RecordedMotion ParseRecordedMotionCsv(std::string_view text, const std::string& source) {
  const std::string file = "motion file '" + source + "'";
  RecordedMotion motion{.name = source};
  std::istringstream in{std::string(text)};
  std::string line;
  bool header = false;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = file + " line " + std::to_string(number);
    if (!header) {
      if (Trimmed(line) != kHeader) {
        throw std::invalid_argument(where + ": expected the header " +
                                    std::string(kHeader));
      }
      header = true;
      continue;
    }
    AddRow(ReadRow(line, where), where, motion);
  }
  if (!header) {
    throw std::invalid_argument(file + ": no header " + std::string(kHeader));
  }
  motion.rests = RestsOf(motion.rate_radps);
  if (motion.rests.size() < 2) {
    throw std::invalid_argument(
        file + ": " + std::to_string(motion.t.size()) + " rows with " +
        std::to_string(motion.rests.size()) +
        " rests; expected at least 2 rests (runs of rows whose w_x_radps, w_y_radps "
        "and w_z_radps are all exactly 0) with a motion between them");
  }
  return motion;
}

RecordedMotion ReadRecordedMotionCsv(const std::string& path) {
  // kMaxMotionRows rows of up to ~170 bytes, with room for comments.
  constexpr TextLimits kLimits{.max_bytes = std::uintmax_t{1} << 32,
                               .max_lines = 2 * kMaxMotionRows,
                               .max_line_bytes = std::size_t{1} << 12,
                               .lines_advice = {}};
  std::string text;
  try {
    text = ReadTextFile(path, "motion file", kLimits);
  } catch (const ConfigError& e) {
    throw std::invalid_argument(e.what());
  }
  RecordedMotion motion = ParseRecordedMotionCsv(text, path);
  motion.sha256 = Sha256Hex(text);
  return motion;
}

std::string RecordedMotionCsv(std::span<const double> t,
                              std::span<const Eigen::Vector3d> specific_force_mps2,
                              std::span<const Eigen::Vector3d> rate_radps,
                              const std::string& comment) {
  if (specific_force_mps2.size() != t.size() || rate_radps.size() != t.size()) {
    throw std::invalid_argument(
        "RecordedMotionCsv: " + std::to_string(t.size()) + " times, " +
        std::to_string(specific_force_mps2.size()) + " specific forces and " +
        std::to_string(rate_radps.size()) + " rates; expected one of each per time");
  }
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  out << kHeader << '\n';
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Vector3d& f = specific_force_mps2[k];
    const Eigen::Vector3d& w = rate_radps[k];
    out << NumberText(t[k]) << ',' << NumberText(f.x()) << ',' << NumberText(f.y()) << ','
        << NumberText(f.z()) << ',' << NumberText(w.x()) << ',' << NumberText(w.y())
        << ',' << NumberText(w.z()) << '\n';
  }
  return out.str();
}

}  // namespace mpcal::sim
