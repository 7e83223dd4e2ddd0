// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A change to a study as a value: settings of the study file's keys, each in the
// key's own unit, as a user writes it (bias_mg in mg, pose_error_deg in degrees),
// applied by one function. A study file is read as such a patch of its keys; --set,
// --trials and --seed, the points of a parameter_sweep, fit-table's fitted noise and
// the Python module change a study the same way, never through YAML text.
//
//   StudyConfig study = LoadStudyConfig("table1.yaml");
//   study = Patched(study, {{.key = "trials", .value = std::int64_t{500}},
//                           {.key = "gyroscope.rig.pose_error_deg", .value = 0.1}});

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "experiments/config/study_config.h"

namespace mpcal::experiments {

// A value of a key (study_schema.h says which alternative each key takes; a number
// key takes an integer too). Positions: a set's name or PATH.csv (std::string), a
// list of [x, y, z] (std::vector<Eigen::Vector3d>) or, for position_sets, a list of
// names (std::vector<std::string>).
using SettingValue =
    std::variant<bool, std::int64_t, double, std::string, Eigen::Vector3d,
                 std::vector<std::int64_t>, std::vector<double>, std::vector<std::string>,
                 std::vector<Eigen::Vector3d>>;

struct Setting {
  std::string key;  // a value key of the schema, dotted: "gyroscope.rig.pose_error_deg"
  SettingValue value;
  // How it was given, for messages: the override's text ("trials=10") or a place in a
  // file; "" from code.
  std::string origin = "";
};
using StudyPatch = std::vector<Setting>;

// Applies every setting to `study`, in the schema's order of keys (study first,
// whatever the order of the patch), after checking each value against its key's own
// rule (type, range); a setting of a sensor, section or kind the study lacks adds
// it. Throws KeyError naming the key (an unknown key, a key given twice, a value out
// of its range or of the wrong type). The rules between keys are Validate's
// (study_config.h): a patched study is checked by Patched, or by its caller.
void Apply(StudyConfig& study, const StudyPatch& patch);

// `study` with `patch` applied, validated.
StudyConfig Patched(StudyConfig study, const StudyPatch& patch);

// The value as a study file writes it in flow style: numbers as the shortest text
// that reads back as the same double (estimators/base/number_text.h), lists as
// [a, b, c], texts as they are.
std::string ValueText(const SettingValue& value);
// "key=value", as --set takes it.
std::string SettingText(const Setting& setting);

}  // namespace mpcal::experiments
