// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// imucal's section list: a JSON object of named regions of a six-face session, in
// sample indices (rows from 0, start inclusive, end exclusive: its
// data.iloc[start:end]),
//
//   {"x_p": {"start": 540, "end": 1271}, "x_a": {...}, "y_p": ..., "y_a": ...,
//    "z_p": ..., "z_a": ..., "x_rot": ..., "y_rot": ..., "z_rot": ...}
//
// the static faces of [Ferraris1995] as imucal names them: x_p the x axis up (the
// accelerometer's x reads +g), x_a the x axis down (-g), and rotations about each
// axis (*_rot). Each face is one interval of the six-position method with its known
// direction, the specific force in the sensor frame: x_p +e_x, x_a -e_x, y_p +e_y,
// y_a -e_y, z_p +e_z, z_a -e_z. The rotations are the known-angle method's turns
// (RotationIntervals), not intervals of the accelerometer.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/logs/user_intervals.h"

namespace mpcal::experiments {

struct ImucalSection {
  std::string name;  // x_p, ..., z_rot
  int axis = 0;      // 0, 1, 2: x, y, z
  int sign = 0;      // +1 the axis up, -1 down, 0 a rotation about it
  std::int64_t start = 0, end = 0;
  int line = 0;  // of its name in the file
};

// Whether `text` is a section list rather than a CSV: its first character that is
// not blank is '{'.
bool IsSectionList(std::string_view text);
// Whether the file is one: a name ending in .json, or text opening so.
bool IsSectionListFile(const std::filesystem::path& path);

// The sections in the order of their starts. Throws ConfigError "<source>: ..."
// naming the section and key: not JSON or not an object; a section of another name;
// a face missing (the six are needed; the rotations may be absent); a section that is
// no object, without start or end, or with extra keys; start or end not an integer
// in [0, 2^53]; end - start < 2 (an interval needs 2 samples); two sections that
// overlap.
std::vector<ImucalSection> ParseImucalSections(const std::string& text,
                                               const std::string& source);
// The same from a file (16 MiB at the most; ConfigError also when it cannot be read).
std::vector<ImucalSection> ReadImucalSections(const std::filesystem::path& path);

// The faces, in the order of their starts.
std::vector<ImucalSection> Faces(std::span<const ImucalSection> sections);
// The known directions of the faces, in the order of their starts (above).
std::vector<Eigen::Vector3d> FaceDirections(std::span<const ImucalSection> sections);

// What a calibration says of the list: the faces used, in which order, and the
// rotations: the gyroscope's turns of known angle (`turns_used`), or read and not
// used.
std::string SectionListNote(std::span<const ImucalSection> sections,
                            const std::string& source, bool turns_used);

// The text of a section list of these sections, in their order, each {"start",
// "end"} (ParseImucalSections reads it back; `line` is not written).
// A turn about one of the fixture's axes in the log's time [s] (x_rot, y_rot,
// z_rot): its samples with start_s <= t <= end_s.
struct RotationInterval {
  std::string name;  // the section's, for messages
  double start_s = 0.0, end_s = 0.0;
  int axis = 0;  // 0, 1, 2
};

// The rotations as intervals of the log's times, mapped as FaceIntervals maps the
// faces (and refused as it refuses them).
std::vector<RotationInterval> RotationIntervals(std::span<const ImucalSection> sections,
                                                const std::string& source,
                                                std::span<const double> t,
                                                std::optional<double> sample_rate_hz,
                                                const std::string& log_source);

std::string ImucalSectionsJson(std::span<const ImucalSection> sections);

// The faces as intervals of the log's times `t`: sample k is row k, or, for a log
// whose times were made at a sample rate (`sample_rate_hz`: the index or row over
// it), the row at t_0 + k / R (so rows a reader dropped, glitches, move nothing).
// Each interval runs from the time of its first sample to that of its last
// (end - 1). Throws ConfigError "<source>:<line>: section '<name>': ..." naming the
// log when a section ends beyond it.
UserIntervalFile FaceIntervals(std::span<const ImucalSection> sections,
                               const std::string& source, std::span<const double> t,
                               std::optional<double> sample_rate_hz,
                               const std::string& log_source);

}  // namespace mpcal::experiments
