// SPDX-License-Identifier: BSD-3-Clause
// manifest.json and run.json after a run of every study kind: every field present (and
// no other), each with the value of the run that wrote it; the manifest the same bytes
// for another run of the same command (on another number of threads); after an
// interruption and a resume, the counts and times of both invocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "estimators/base/digest.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/output/build_info.h"
#include "experiments/studies/run_study.h"
#include "sim/position_set.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kHeader = R"(
name: manifested
seed: 23
noise_generation: aggregate
sample_rate_hz: 819.2
)";

struct Kind {
  std::string yaml;
  std::string name;  // StudyKindName
  std::size_t points = 0;
};

// One small study of every kind, 200 trials per point.
std::vector<Kind> StudiesOfEveryKind() {
  return {
      {Concat({"study: monte_carlo\npositions: cube26\nsamples_per_position: 4100\n"
               "trials: 200",
               kHeader, kAccelerometerYaml, kGyroscopeYaml}),
       "monte_carlo", 1},
      {Concat({"study: sample_size_sweep\npositions: cube26\n"
               "samples_per_position: [100, 1000]\ntrials_at_samples_per_position: []\n"
               "trials: 200",
               kHeader, kAccelerometerYaml}),
       "sample_size_sweep", 2},
      {Concat({"study: position_sets\npositions: [cube26, cube14]\n"
               "samples_per_position: 4100\ntrials: 200",
               kHeader, kGyroscopeYaml}),
       "position_sets", 2},
      {Concat({"study: parameter_sweep\npositions: cube26\nsamples_per_position: 4100\n"
               "sweep:\n  keys: [accelerometer.rig.pose_error_deg]\n  values: [0, 0.1]\n"
               "  methods: [mspm, mpm]\ntrials: 200",
               kHeader, kAccelerometerYaml}),
       "parameter_sweep", 4},
  };
}

RunStudyOptions Options(const fs::path& dir) {
  RunStudyOptions o;
  o.out_dir = dir;
  o.threads = 2;
  o.block_size = 64;
  o.command_line = "mpcal run 'the study.yaml' --threads 2";
  o.study_source = "the study.yaml";
  return o;
}

json ReadManifest(const fs::path& dir) {
  return json::parse(ReadFile(dir / "manifest.json"));
}
json ReadRunRecord(const fs::path& dir) {
  return json::parse(ReadFile(dir / "run.json"));
}

// What the results depend on: the same for every run of one command.
const std::set<std::string> kManifestFields = {"mpcal_version",
                                               "command",
                                               "config_source",
                                               "config_resolved",
                                               "inputs",
                                               "study",
                                               "name",
                                               "seed",
                                               "trials_requested",
                                               "trials_done",
                                               "points_requested",
                                               "points_done",
                                               "interrupted",
                                               "complete",
                                               "block_size",
                                               "outputs"};
// How the run went: its build, where it ran, its history and times.
const std::set<std::string> kRunFields = {
    "git_revision", "compiler", "build_type",  "resumed",           "invocations",
    "ranks",        "threads",  "wall_time_s", "total_wall_time_s", "trials_per_s"};

void ExpectExactlyTheFields(const json& m, const std::set<std::string>& fields) {
  std::set<std::string> found;
  for (const auto& [key, value] : m.items()) found.insert(key);
  EXPECT_EQ(found, fields);
}

// What the binary says of itself, recorded as it says it: the version in the
// manifest, the rest of the build in run.json.
void ExpectTheBuild(const json& m, const json& r) {
  EXPECT_EQ(m.at("mpcal_version"), std::string(Version()));
  EXPECT_EQ(r.at("git_revision"), std::string(GitRevision()));
  EXPECT_EQ(r.at("compiler"), std::string(Compiler()));
  EXPECT_EQ(r.at("build_type"), std::string(BuildType()));
  EXPECT_FALSE(m.at("mpcal_version").get<std::string>().empty());
  for (const char* key : {"git_revision", "compiler"}) {
    EXPECT_FALSE(r.at(key).get<std::string>().empty()) << key;
  }
}

// config_resolved is a study file of its own: it reads back as the same study, and
// writing that again gives the same text.
void ExpectTheResolvedStudy(const json& m, const StudyConfig& config) {
  const std::string text = m.at("config_resolved").get<std::string>();
  const StudyConfig back = ParseStudyConfig(text, "resolved.yaml");
  EXPECT_EQ(back, config);
  EXPECT_EQ(WriteStudyYaml(back), text);
}

// The times (run.json): this invocation's wall time, all invocations' together, and
// the throughput over them, trials_done (of the manifest) / total_wall_time_s.
void ExpectTheTimes(const json& m, const json& r) {
  const double wall = r.at("wall_time_s").get<double>();
  const double total = r.at("total_wall_time_s").get<double>();
  const double rate = r.at("trials_per_s").get<double>();
  EXPECT_TRUE(std::isfinite(wall) && wall > 0.0) << wall;
  EXPECT_TRUE(std::isfinite(total) && total >= wall) << total;
  EXPECT_TRUE(std::isfinite(rate) && rate > 0.0) << rate;
  EXPECT_DOUBLE_EQ(rate, m.at("trials_done").get<double>() / total);
}

TEST(Manifest, EveryKindRecordsEveryFieldOfACompleteRun) {
  for (const Kind& kind : StudiesOfEveryKind()) {
    SCOPED_TRACE(kind.name);
    const StudyConfig config = ParseStudyConfig(kind.yaml, "the study.yaml");
    const TempDir dir = FreshTempDir("manifest_" + kind.name);
    const StudyRun run = RunStudy(config, Options(dir));
    ASSERT_TRUE(run.outcome.complete);
    const json m = ReadManifest(dir);
    const json r = ReadRunRecord(dir);
    ExpectExactlyTheFields(m, kManifestFields);
    ExpectExactlyTheFields(r, kRunFields);
    ExpectTheBuild(m, r);
    EXPECT_EQ(m.at("command"), "mpcal run 'the study.yaml' --threads 2");
    EXPECT_EQ(m.at("config_source"), "the study.yaml");
    ExpectTheResolvedStudy(m, config);
    EXPECT_EQ(m.at("inputs"), json::array());
    EXPECT_EQ(m.at("study"), kind.name);
    EXPECT_EQ(m.at("name"), "manifested");
    EXPECT_EQ(m.at("seed"), 23);
    const std::int64_t trials = 200 * static_cast<std::int64_t>(kind.points);
    EXPECT_EQ(m.at("trials_requested"), trials);
    EXPECT_EQ(m.at("trials_done"), trials);
    EXPECT_EQ(m.at("points_requested"), kind.points);
    EXPECT_EQ(m.at("points_done"), kind.points);
    EXPECT_EQ(m.at("interrupted"), false);
    EXPECT_EQ(m.at("complete"), true);
    EXPECT_EQ(m.at("block_size"), 64);
    EXPECT_EQ(r.at("resumed"), false);
    EXPECT_EQ(r.at("invocations"), 1);
    EXPECT_EQ(r.at("ranks"), 1);
    EXPECT_EQ(r.at("threads"), 2);
    ExpectTheTimes(m, r);
  }
}

// The manifest is the same bytes for the same command, however it runs (here on one
// thread instead of two): what differs goes to run.json.
TEST(Manifest, IsTheSameBytesForAnotherRunOfTheSameCommand) {
  const StudyConfig config =
      ParseStudyConfig(StudiesOfEveryKind()[0].yaml, "the study.yaml");
  const TempDir a = FreshTempDir("manifest_again_a"),
                b = FreshTempDir("manifest_again_b");
  RunStudy(config, Options(a));
  RunStudyOptions one = Options(b);
  one.threads = 1;
  RunStudy(config, one);
  EXPECT_EQ(ReadFile(a / "manifest.json"), ReadFile(b / "manifest.json"));
  EXPECT_EQ(ReadFile(a / "report.md"), ReadFile(b / "report.md"));
  EXPECT_EQ(ReadRunRecord(b).at("threads"), 1);
}

// A positions CSV is an input: its path and the SHA-256 of its bytes.
TEST(Manifest, RecordsTheInputFilesWithTheirDigests) {
  const TempDir dir = FreshTempDir("manifest_inputs");
  fs::create_directories(dir);
  const fs::path csv = dir / "set.csv";
  std::ofstream(csv) << sim::PositionSetCsv(sim::MakePositionSet("cube26").directions,
                                            "cube26");
  const StudyConfig config = ParseStudyConfig(
      StudiesOfEveryKind()[0].yaml, "the study.yaml", {"positions=" + csv.string()});
  RunStudy(config, Options(dir / "out"));
  const json m = ReadManifest(dir / "out");
  EXPECT_EQ(m.at("inputs"),
            json::array({json::array({csv.string(), FileSha256Hex(csv)})}));
  ExpectTheResolvedStudy(m, config);
}

// Interrupted (a stop after 256 of 2000 trials), the manifest says so and counts
// what was done; resumed, it counts both invocations, and the times add up.
TEST(Manifest, AnInterruptedAndResumedRunCountsBothInvocations) {
  const StudyConfig config =
      ParseStudyConfig(StudiesOfEveryKind()[0].yaml, "the study.yaml", {"trials=2000"});
  const TempDir dir = FreshTempDir("manifest_resumed");
  std::atomic<bool> stop{false};
  RunStudyOptions o = Options(dir);
  o.stop = &stop;
  o.on_progress = [&](std::int64_t done, std::int64_t) {
    if (done >= 256) stop.store(true);
  };
  const StudyRun stopped = RunStudy(config, o);
  ASSERT_FALSE(stopped.outcome.complete);
  const json first = ReadManifest(dir);
  const json first_run = ReadRunRecord(dir);
  ExpectExactlyTheFields(first, kManifestFields);
  ExpectExactlyTheFields(first_run, kRunFields);
  EXPECT_EQ(first.at("interrupted"), true);
  EXPECT_EQ(first.at("complete"), false);
  EXPECT_EQ(first_run.at("resumed"), false);
  EXPECT_EQ(first_run.at("invocations"), 1);
  EXPECT_EQ(first.at("trials_requested"), 2000);
  EXPECT_EQ(first.at("trials_done"), stopped.outcome.trials_done);
  EXPECT_GE(first.at("trials_done").get<std::int64_t>(), 256);
  EXPECT_LT(first.at("trials_done").get<std::int64_t>(), 2000);
  EXPECT_EQ(first.at("points_requested"), 1);
  EXPECT_EQ(first.at("points_done"), 0);
  ExpectTheTimes(first, first_run);

  RunStudyOptions again = Options(dir);
  again.resume = true;
  ASSERT_TRUE(RunStudy(config, again).outcome.complete);
  const json second = ReadManifest(dir);
  const json second_run = ReadRunRecord(dir);
  ExpectExactlyTheFields(second, kManifestFields);
  ExpectExactlyTheFields(second_run, kRunFields);
  EXPECT_EQ(second.at("interrupted"), false);
  EXPECT_EQ(second.at("complete"), true);
  EXPECT_EQ(second_run.at("resumed"), true);
  EXPECT_EQ(second_run.at("invocations"), 2);
  EXPECT_EQ(second.at("trials_done"), 2000);
  EXPECT_EQ(second.at("points_done"), 1);
  ExpectTheTimes(second, second_run);
  // The checkpoint carried the first invocation's time up to its last checkpoint,
  // which it wrote before it took the time its own run.json records.
  const double carried = second_run.at("total_wall_time_s").get<double>() -
                         second_run.at("wall_time_s").get<double>();
  EXPECT_GT(carried, 0.0);
  EXPECT_LE(carried, first_run.at("total_wall_time_s").get<double>());
}

}  // namespace
}  // namespace mpcal::experiments::testing
