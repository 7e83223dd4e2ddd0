// SPDX-License-Identifier: BSD-3-Clause
// The schema (study_schema.h) and its documentation agree: every key of the schema
// has a row in experiments/configs/README.md, every row there is a key, and every
// key example.yaml writes (or shows in a comment) is one of the schema's.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <regex>
#include <set>
#include <string>
#include <vector>

#include "experiments/config/study_schema.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

std::string ConfigsFile(const std::string& name) {
  return std::string(MPCAL_SOURCE_DIR) + "/experiments/configs/" + name;
}

std::string LastPart(const std::string& path) { return path.substr(path.rfind('.') + 1); }

std::set<std::string> SchemaNames() {
  std::set<std::string> names;
  for (const std::string& path : SchemaKeyPaths()) names.insert(LastPart(path));
  return names;
}

// The first cell of every row of the README's key tables (those whose header's
// first cell is "key"), without its backquotes: "| `bias_mg` | list of 3 | ..."
// gives "bias_mg".
std::vector<std::string> DocumentedKeys(const std::string& readme) {
  static const std::regex kRow(R"(^\|\s*`([^`]+)`\s*\|)");
  std::vector<std::string> keys;
  bool key_table = false;
  for (const std::string& line : Lines(readme)) {
    if (!line.starts_with("|")) {
      key_table = false;
      continue;
    }
    if (line.starts_with("| key |")) key_table = true;
    std::smatch match;
    if (key_table && std::regex_search(line, match, kRow)) keys.push_back(match[1]);
  }
  return keys;
}

TEST(SchemaDocs, SchemaKeyPathsAreTheValueKeysOfEverySection) {
  const std::vector<std::string> paths = SchemaKeyPaths();
  const std::set<std::string> unique(paths.begin(), paths.end());
  EXPECT_EQ(unique.size(), paths.size());
  for (const char* path :
       {"study", "positions", "sweep.keys", "sweep.methods", "accelerometer.bias_mg",
        "accelerometer.noise.white_sigma_mg", "accelerometer.rig.pose_error_deg",
        "gyroscope.noise.turn_on_bias_dps", "gyroscope.rig.site_latitude_deg"}) {
    EXPECT_TRUE(unique.contains(path)) << path;
  }
  // Sections are not value keys.
  for (const char* section :
       {"sweep", "accelerometer", "accelerometer.noise", "gyroscope.rig"}) {
    EXPECT_FALSE(unique.contains(section)) << section;
  }
}

TEST(SchemaDocs, EveryKeyOfTheSchemaHasARowInTheReadme) {
  const std::string readme = ReadFile(ConfigsFile("README.md"));
  ASSERT_FALSE(readme.empty());
  const std::vector<std::string> documented = DocumentedKeys(readme);
  const std::set<std::string> rows(documented.begin(), documented.end());
  for (const std::string& path : SchemaKeyPaths()) {
    EXPECT_TRUE(rows.contains(LastPart(path)))
        << "'" << path << "' has no row `" << LastPart(path) << "` in README.md";
  }
  // The sections have rows of their own too.
  for (const char* section :
       {"sweep", "accelerometer", "gyroscope", "noise", "rig", "population_sd", "spec"}) {
    EXPECT_TRUE(rows.contains(section)) << section;
  }
}

TEST(SchemaDocs, EveryRowOfTheReadmeIsAKeyOfTheSchema) {
  const std::set<std::string> names = SchemaNames();
  const std::vector<std::string> documented =
      DocumentedKeys(ReadFile(ConfigsFile("README.md")));
  EXPECT_GT(documented.size(), 40u);
  for (const std::string& key : documented) {
    const bool section = key == "sweep" || key == "accelerometer" || key == "gyroscope" ||
                         key == "noise" || key == "rig" || key == "population_sd" ||
                         key == "spec" || key == "navigation";
    EXPECT_TRUE(names.contains(key) || section)
        << "README.md documents `" << key << "`, which is not in the schema";
  }
}

// The dotted paths of the value keys of `node`, a map (a section recurses).
void CollectPaths(const YAML::Node& node, const std::string& prefix,
                  std::vector<std::string>& out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string path =
        prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
    if (it->second.IsMap()) {
      CollectPaths(it->second, path, out);
    } else {
      out.push_back(path);
    }
  }
}

TEST(SchemaDocs, EveryKeyOfExampleYamlIsInTheSchema) {
  const std::vector<std::string> schema = SchemaKeyPaths();
  const std::set<std::string> paths(schema.begin(), schema.end());
  const std::string text = ReadFile(ConfigsFile("example.yaml"));
  ASSERT_FALSE(text.empty());
  std::vector<std::string> written;
  CollectPaths(YAML::Load(text), "", written);
  EXPECT_GT(written.size(), 20u);
  for (const std::string& path : written) {
    EXPECT_TRUE(paths.contains(path)) << "example.yaml: '" << path << "'";
  }
  // The optional keys it shows in comments ("# transition_s: 0", "#   rig:").
  static const std::regex kCommentedKey(R"(^\s*#\s*([a-z][a-z0-9_]*):(\s|$))");
  const std::set<std::string> names = SchemaNames();
  int commented = 0;
  for (const std::string& line : Lines(text)) {
    std::smatch match;
    if (!std::regex_search(line, match, kCommentedKey)) continue;
    ++commented;
    const std::string key = match[1];
    EXPECT_TRUE(names.contains(key) || key == "rig") << "example.yaml: " << line;
  }
  EXPECT_GT(commented, 10);
}

}  // namespace
}  // namespace mpcal::experiments::testing
