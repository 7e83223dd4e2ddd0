// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/logs/imucal_sections.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "estimators/base/config_error.h"
#include "estimators/base/text_file.h"

namespace mpcal::experiments {
namespace {

using nlohmann::json;

constexpr std::int64_t kMaxSample = std::int64_t{1} << 53;

// A section list is a few hundred bytes.
constexpr TextLimits kSectionListLimits{.max_bytes = std::uintmax_t{1} << 24,
                                        .max_lines = std::uintmax_t{1} << 24,
                                        .max_line_bytes = std::size_t{1} << 24,
                                        .lines_advice = {}};

struct SectionName {
  const char* name;
  int axis, sign;
};
constexpr std::array<SectionName, 9> kSections = {{{"x_p", 0, 1},
                                                   {"x_a", 0, -1},
                                                   {"y_p", 1, 1},
                                                   {"y_a", 1, -1},
                                                   {"z_p", 2, 1},
                                                   {"z_a", 2, -1},
                                                   {"x_rot", 0, 0},
                                                   {"y_rot", 1, 0},
                                                   {"z_rot", 2, 0}}};

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw ConfigError(source + ": " + what);
}

// The line of `"name"` in the text (1 when not found).
int LineOf(const std::string& text, const std::string& name) {
  const std::size_t at = text.find("\"" + name + "\"");
  if (at == std::string::npos) return 1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

std::int64_t Sample(const json& section, const char* key, const std::string& where) {
  if (!section.contains(key)) Fail(where, std::string("no key '") + key + "'");
  const json& v = section.at(key);
  const bool ok = v.is_number_integer() &&
                  !(v.is_number_unsigned() &&
                    v.get<std::uint64_t>() > static_cast<std::uint64_t>(kMaxSample)) &&
                  v.get<std::int64_t>() >= 0 && v.get<std::int64_t>() <= kMaxSample;
  if (!ok) {
    Fail(where, std::string(key) + " " + v.dump() +
                    " must be a sample index, an integer in [0, 2^53]");
  }
  return v.get<std::int64_t>();
}

ImucalSection ParseSection(const SectionName& s, const json& j, const std::string& text,
                           const std::string& source) {
  ImucalSection section{.name = s.name,
                        .axis = s.axis,
                        .sign = s.sign,
                        .start = 0,
                        .end = 0,
                        .line = LineOf(text, s.name)};
  const std::string where =
      source + ":" + std::to_string(section.line) + ": section '" + s.name + "'";
  if (!j.is_object()) Fail(where, "must be an object {\"start\": ..., \"end\": ...}");
  for (const auto& item : j.items()) {
    if (item.key() != "start" && item.key() != "end") {
      Fail(where, "unknown key '" + item.key() + "' (a section has start and end)");
    }
  }
  section.start = Sample(j, "start", where);
  section.end = Sample(j, "end", where);
  if (section.end - section.start < 2) {
    Fail(where, "end " + std::to_string(section.end) + " must be at least start " +
                    std::to_string(section.start) +
                    " + 2 (end is exclusive; an interval needs 2 samples)");
  }
  return section;
}

void CheckNoOverlap(const std::vector<ImucalSection>& sorted, const std::string& source) {
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    const ImucalSection& a = sorted[k - 1];
    const ImucalSection& b = sorted[k];
    if (b.start >= a.end) continue;
    Fail(source + ":" + std::to_string(b.line),
         "section '" + b.name + "' (start " + std::to_string(b.start) +
             ") overlaps section '" + a.name + "' (" + std::to_string(a.start) + " to " +
             std::to_string(a.end) + ")");
  }
}

}  // namespace

bool IsSectionList(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string_view::npos && text[first] == '{';
}

std::vector<ImucalSection> ParseImucalSections(const std::string& text,
                                               const std::string& source) {
  CheckText(text, kSectionListLimits, source, "section list");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    Fail(source, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) Fail(source, "a section list is a JSON object of sections");
  for (const auto& item : j.items()) {
    const std::string& key = item.key();
    if (std::none_of(kSections.begin(), kSections.end(),
                     [&](const SectionName& s) { return key == s.name; })) {
      Fail(source + ":" + std::to_string(LineOf(text, key)),
           "unknown section '" + key +
               "' (imucal's are x_p, x_a, y_p, y_a, z_p, z_a, x_rot, y_rot, z_rot)");
    }
  }
  std::vector<ImucalSection> sections;
  for (const SectionName& s : kSections) {
    if (!j.contains(s.name)) {
      if (s.sign == 0) continue;
      Fail(source, std::string("no section '") + s.name +
                       "': the six faces x_p, x_a, y_p, y_a, z_p, z_a are needed");
    }
    sections.push_back(ParseSection(s, j.at(s.name), text, source));
  }
  std::sort(
      sections.begin(), sections.end(),
      [](const ImucalSection& a, const ImucalSection& b) { return a.start < b.start; });
  CheckNoOverlap(sections, source);
  return sections;
}

std::vector<ImucalSection> ReadImucalSections(const std::filesystem::path& path) {
  return ParseImucalSections(ReadTextFile(path, "section list", kSectionListLimits),
                             path.string());
}

std::vector<ImucalSection> Faces(std::span<const ImucalSection> sections) {
  std::vector<ImucalSection> faces;
  std::copy_if(sections.begin(), sections.end(), std::back_inserter(faces),
               [](const ImucalSection& s) { return s.sign != 0; });
  return faces;
}

std::vector<Eigen::Vector3d> FaceDirections(std::span<const ImucalSection> sections) {
  std::vector<Eigen::Vector3d> directions;
  for (const ImucalSection& face : Faces(sections)) {
    directions.push_back(static_cast<double>(face.sign) *
                         Eigen::Vector3d::Unit(face.axis));
  }
  return directions;
}

std::string SectionListNote(std::span<const ImucalSection> sections,
                            const std::string& source, bool turns_used) {
  std::string faces, rotations;
  for (const ImucalSection& s : sections) {
    std::string& list = s.sign == 0 ? rotations : faces;
    list += (list.empty() ? "" : ", ") + s.name;
  }
  return source + ": the faces " + faces +
         " as the intervals, in this order (x_p: the x axis up, +g on x; x_a: down)" +
         (rotations.empty() ? std::string()
                            : "; the rotations " + rotations +
                                  (turns_used ? " as the gyroscope's turns of known angle"
                                              : " read and not used (they are the "
                                                "known-angle method's: --sensor imu)"));
}

bool IsSectionListFile(const std::filesystem::path& path) {
  if (path.extension() == ".json") return true;
  std::ifstream in(path, std::ios::binary);
  std::string start(64, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  return IsSectionList(start);
}

namespace {

// The sample of each row: k, or round((t_k - t_0) R).
std::vector<std::int64_t> SampleNumbers(std::span<const double> t,
                                        std::optional<double> sample_rate_hz) {
  std::vector<std::int64_t> sample(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    sample[k] =
        sample_rate_hz
            ? static_cast<std::int64_t>(std::llround((t[k] - t[0]) * *sample_rate_hz))
            : static_cast<std::int64_t>(k);
  }
  return sample;
}

// The times of the first and last sample of section s.
std::pair<double, double> SectionTimes(const ImucalSection& s,
                                       std::span<const std::int64_t> sample,
                                       std::span<const double> t,
                                       const std::string& source,
                                       const std::string& log_source) {
  const auto first = std::lower_bound(sample.begin(), sample.end(), s.start);
  const auto past = std::lower_bound(sample.begin(), sample.end(), s.end);
  if (sample.empty() || s.end - 1 > sample.back() || past - first < 2) {
    Fail(source + ":" + std::to_string(s.line),
         "section '" + s.name + "': end " + std::to_string(s.end) +
             " is beyond the log '" + log_source + "' (its samples are 0 to " +
             std::to_string(sample.empty() ? 0 : sample.back()) + ")");
  }
  return {t[first - sample.begin()], t[past - sample.begin() - 1]};
}

}  // namespace

UserIntervalFile FaceIntervals(std::span<const ImucalSection> sections,
                               const std::string& source, std::span<const double> t,
                               std::optional<double> sample_rate_hz,
                               const std::string& log_source) {
  const std::vector<std::int64_t> sample = SampleNumbers(t, sample_rate_hz);
  UserIntervalFile file{.source = source, .intervals = {}};
  for (const ImucalSection& s : Faces(sections)) {
    const auto [start, end] = SectionTimes(s, sample, t, source, log_source);
    file.intervals.push_back(
        UserInterval{.start_s = start, .end_s = end, .line = s.line});
  }
  return file;
}

std::vector<RotationInterval> RotationIntervals(std::span<const ImucalSection> sections,
                                                const std::string& source,
                                                std::span<const double> t,
                                                std::optional<double> sample_rate_hz,
                                                const std::string& log_source) {
  const std::vector<std::int64_t> sample = SampleNumbers(t, sample_rate_hz);
  std::vector<RotationInterval> turns;
  for (const ImucalSection& s : sections) {
    if (s.sign != 0) continue;
    const auto [start, end] = SectionTimes(s, sample, t, source, log_source);
    turns.push_back({.name = s.name, .start_s = start, .end_s = end, .axis = s.axis});
  }
  return turns;
}

std::string ImucalSectionsJson(std::span<const ImucalSection> sections) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const ImucalSection& s : sections) {
    j[s.name] = {{"start", s.start}, {"end", s.end}};
  }
  return j.dump(2) + "\n";
}

}  // namespace mpcal::experiments
