// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A study file: YAML read into a study (StudyConfig) and written from one. Reading
// turns the file's keys, the --set overrides and the command line's typed settings
// into one patch (study_patch.h), applies it to an empty study and validates the
// result; every message names the file and line (or the override) of the key. Read
// -> write -> read is the identity.

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_patch.h"

namespace mpcal::experiments {

// Loads `path`, applies each --set override "key.path=value" (the value is YAML as a
// user writes it: a scalar or a flow sequence such as [1, 0, 0]) and then each typed
// setting of `settings` (--trials, --seed; an override of a key the file gives wins),
// and validates. A relative PATH.csv the file gives as `positions` (or in its list
// of sets), and a relative `log.motion`, is relative to the file's folder, so that a
// folder of a study and its files works from anywhere and after a move; one an override
// gives is relative to the current folder, as a command line's paths are. Throws
// ConfigError naming the file, line or override, and key.
StudyConfig LoadStudyConfig(const std::string& path,
                            const std::vector<std::string>& overrides = {},
                            const StudyPatch& settings = {});
// The same from text; `source` names it in messages.
StudyConfig ParseStudyConfig(const std::string& yaml_text, std::string_view source,
                             const std::vector<std::string>& overrides = {},
                             const StudyPatch& settings = {});

// The same from a tree built in code (the Python module's dict): its nodes have no
// place in a file, so every message names `source` and the key. A relative PATH.csv
// is relative to the current folder.
StudyConfig ReadStudyConfigTree(const YAML::Node& root, std::string_view source);

// The study as a study file, resolved: every key the study holds a value of, its
// defaults written out (transition_s: 0, the log's motion, weighting: diagonal),
// leaving out only what is off or absent (a noise process of 0, the ideal rig, an
// absent section, a spec not given); numbers in each key's unit with the fewest
// digits that read back as the same value; `comment`'s lines first, as '#' lines. A
// person reads it, and ParseStudyConfig gives the same study again.
std::string WriteStudyYaml(const StudyConfig& study, std::string_view comment = "");

// The value a user wrote for `key` (YAML text, as a --set value or a sweep value)
// as the key takes it; KeyError naming the key when it is not of the key's type.
SettingValue ReadValueText(const std::string& key, const std::string& text,
                           StudyKind kind);
// The same from a node built in code (plain scalars tagged "?", strings "!").
SettingValue ReadValueNode(const std::string& key, const YAML::Node& node,
                           StudyKind kind);

}  // namespace mpcal::experiments
