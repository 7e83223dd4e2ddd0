// SPDX-License-Identifier: BSD-3-Clause
// The files release 0.1 wrote (tests/experiments/data/release_0_1/, README there)
// read with today's readers: its shards' blocks are the blocks this engine computes
// and merge to the files that release's `mpcal merge` wrote; its checkpoints hold the
// state of the blocks before their interruption, merged as that release merged them,
// and give the summary.csv its interrupted runs wrote. That release did not have the
// maxima (abs_error_max): they read as none, and their column is empty.
//
// `mpcal merge` itself refuses shards of another binary (FingerprintMismatch: the
// study as this binary loads it must be the one the shards were run with); here the
// shards' blocks go through the merge's own path, RunStudy with the blocks read from
// the shards, less that check.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/engine/block_codec.h"
#include "experiments/output/checkpoint_file.h"
#include "experiments/output/shard_file.h"
#include "experiments/output/summary.h"
#include "experiments/studies/run_study.h"
#include "experiments/studies/sensor_setup.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = MPCAL_SOURCE_DIR;
const fs::path kRoot = kSource / "tests/experiments/data/release_0_1";

// The studies of the shard fixtures, each a folder with shard_1 ... shard_N.
const char* const kShardStudies[] = {"two_sensors", "one_sensor", "sweep",
                                     "integration", "population", "binned"};
const char* const kInterruptedStudies[] = {
    "interrupted_two_sensors", "interrupted_population", "interrupted_integration"};
// The studies of the gyroscope by integration, whose fits are iterative.
const std::set<std::string> kIntegrationStudies = {"integration",
                                                   "interrupted_integration"};

// A study's shards read back: their header (of shard 1) and every block, in the
// study's block order.
struct SavedShards {
  ShardHeader header;
  std::vector<BlockResult> blocks;
};

SavedShards ReadShards(const fs::path& study_dir) {
  SavedShards saved;
  for (std::int64_t i = 1;; ++i) {
    const fs::path dir = study_dir / ("shard_" + std::to_string(i));
    if (!fs::exists(dir)) break;
    ShardReader reader = OpenShard(dir);
    const ShardHeader& h = reader.header();
    if (i == 1) {
      saved.header = h;
      saved.blocks.resize(static_cast<std::size_t>(h.study_blocks));
    }
    EXPECT_TRUE(reader.complete());
    for (std::int64_t k = 0; k < reader.blocks(); ++k) {
      saved.blocks[static_cast<std::size_t>(h.shard.StudyBlock(k))] = reader.Next();
    }
  }
  return saved;
}

// The study a shard's run loaded, loaded again as the merge does (its path is
// relative to the repository's root, where the fixtures were made).
StudyConfig StudyOf(const ShardHeader& h) {
  return LoadStudyConfig((kSource / h.config_path).string(), h.overrides);
}

// Blocks read back, handed to the engine in the order it claims them (the shards'
// ShardBlocks of study_shard.cc, from memory).
class SavedBlocks final : public RemoteWorkers<BlockResult> {
 public:
  explicit SavedBlocks(const std::vector<BlockResult>& blocks) : blocks_(blocks) {}
  int threads() const override { return 1; }
  void Serve(BlockPort<BlockResult>& port) override {
    for (;;) {
      const std::int64_t b = port.Claim();
      if (b == BlockPort<BlockResult>::kNoMore) return;
      if (b == BlockPort<BlockResult>::kNoRoom) {
        port.Wait(std::chrono::milliseconds(1));
        continue;
      }
      port.Deliver(b, blocks_[static_cast<std::size_t>(b)]);
    }
  }

 private:
  const std::vector<BlockResult>& blocks_;
};

bool SameRecords(const std::vector<TrialRecord>& a, const std::vector<TrialRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].trial != b[k].trial || a[k].sensor != b[k].sensor ||
        a[k].status != b[k].status || a[k].iterations != b[k].iterations ||
        std::memcmp(a[k].xi.data(), b[k].xi.data(), sizeof(double) * a[k].xi.size()) !=
            0) {
      return false;
    }
  }
  return true;
}

// A state as release 0.1 knew it: without the maxima, which came after.
StudyAccumulator WithoutMaxima(StudyAccumulator a) {
  for (SensorAccumulator& s : a.sensors) {
    s.abs_error_max = {};
    s.frame_rotation_abs_error_max = {};
  }
  return a;
}

// A summary.csv of release 0.1 with the column added since, abs_error_max, empty:
// what its files give today.
std::string WithEmptyMaxima(const std::string& summary) {
  std::string out;
  bool header = true;
  for (const std::string& line : Lines(summary)) {
    out += line + (header ? ",abs_error_max" : ",") + "\n";
    header = false;
  }
  return out;
}

// The summary.csv of one point's state.
std::string SummaryOf(const StudyConfig& config, const StudyAccumulator& point) {
  std::vector<SummaryRow> rows;
  for (std::size_t s = 0; s < config.sensors.size(); ++s) {
    const SensorStudyConfig& sensor = config.sensors[s];
    const std::vector<SummaryRow> of_sensor =
        BuildSummaryRows(sensor, point.sensors[s], SensorBoundsOf(config, sensor));
    rows.insert(rows.end(), of_sensor.begin(), of_sensor.end());
  }
  std::ostringstream summary;
  WriteSummaryCsv(summary, rows);
  return summary.str();
}

// The integration method's fits reach the same minimum by another path of rounding
// than release 0.1's (its Jacobian was the forward tangent of the RK4 stages,
// today's the same derivative as quaternion products: rotation_integration.h), so
// its states are today's to within the fits' convergence, not to the bit. A fit stops
// when the predicted decrease is below cost_tolerance = 1e-12 of the cost
// (nonlinear_least_squares.h): a last step of |J p| <= 1e-6 |r|, in whitened units
// (~70 residuals) about 1e-5 of a parameter's standard deviation. So every count the
// same, and every statistic of a parameter within 1e-4 of its standard deviation
// (the column std), every other number (ratios, percentages) within 1e-4 of itself.
void ExpectWithinConvergence(const std::string& saved, const std::string& computed) {
  static const std::set<std::string> kInParameterUnits = {
      "mean_estimate", "bias",           "std",           "rms_error",
      "rms_ci_low",    "rms_ci_high",    "abs_error_p50", "abs_error_p90",
      "abs_error_p99", "abs_error_p999", "abs_error_max"};
  const std::vector<std::string> a = Lines(saved), b = Lines(computed);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.front(), b.front());
  const std::vector<std::string> header = CsvCells(a.front());
  const auto std_column = std::find(header.begin(), header.end(), "std") - header.begin();
  for (std::size_t r = 1; r < a.size(); ++r) {
    const std::vector<std::string> x = CsvCells(a[r]), y = CsvCells(b[r]);
    ASSERT_EQ(x.size(), y.size());
    const double sd = std::stod(x[static_cast<std::size_t>(std_column)]);
    for (std::size_t c = 0; c < x.size(); ++c) {
      if (x[c] == y[c]) continue;
      const double u = std::stod(x[c]), v = std::stod(y[c]);
      const double scale = kInParameterUnits.count(header[c]) ? sd : std::abs(u);
      EXPECT_LE(std::abs(u - v), 1e-4 * scale) << header[c] << " of " << a[r];
    }
  }
}

// The files of a folder by name, report.md and manifest.json aside (they name the
// binary that wrote them).
std::set<std::string> ComparedFiles(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    // report.md and the manifests say which release made them.
    if (name != "report.md" && name != "manifest.json" && name != "run.json") {
      names.insert(name);
    }
  }
  return names;
}

TEST(PreviousRelease, ItsShardsMergeToTheFilesItsMergeWrote) {
  const TempDir out = FreshTempDir("previous_release_merge");
  for (const char* study : kShardStudies) {
    SCOPED_TRACE(study);
    const SavedShards shards = ReadShards(kRoot / study);
    SavedBlocks blocks(shards.blocks);
    RunStudyOptions options;
    options.out_dir = out / study;
    options.threads = 0;
    options.remote = &blocks;
    options.block_size = shards.header.fingerprint.block_size;
    options.study_command = shards.header.study_command;
    RunStudy(StudyOf(shards.header), options);
    const fs::path recorded = kRoot / study / "merged";
    // Every file the release wrote, and beside them only the tables added since.
    std::set<std::string> written = ComparedFiles(options.out_dir);
    for (const char* added : {"yield.csv", "rig_prediction.csv"}) written.erase(added);
    ASSERT_EQ(written, ComparedFiles(recorded));
    for (const std::string& name : ComparedFiles(recorded)) {
      const std::string old = ReadFile(recorded / name);
      EXPECT_EQ(ReadFile(options.out_dir / name),
                name == "summary.csv" ? WithEmptyMaxima(old) : old)
          << name;
    }
  }
}

// A block as it arrives: encoded and decoded. (An empty sketch arrives in the exact
// form, also one a large point's block started binned; it holds nothing either way.)
BlockResult Travelled(const BlockResult& block, int sensors) {
  std::string bytes;
  AppendBlockResult(block, sensors, bytes);
  return DecodeBlockResult(bytes);
}

// Every block of the shards is the block this engine computes, as it arrives, bit for
// bit; and block_0.bin, as a rank sends it, is the shards' block 0.
TEST(PreviousRelease, ItsBlocksAreTheBlocksThisEngineComputes) {
  for (const char* study : kShardStudies) {
    SCOPED_TRACE(study);
    const SavedShards shards = ReadShards(kRoot / study);
    const StudyConfig config = StudyOf(shards.header);
    const StudyBlocks plan = MakeStudyBlocks(StudyPoints(StudyOf(shards.header)),
                                             shards.header.fingerprint.block_size);
    ASSERT_EQ(plan.schedule.num_blocks(), shards.header.study_blocks);
    for (std::int64_t b = 0; b < plan.schedule.num_blocks(); ++b) {
      const BlockSchedule::Block block = plan.schedule.at(b);
      const PlanPoint& point = plan.plan[block.point];
      const BlockResult computed = Travelled(RunBlock(point, block.begin, block.end),
                                             static_cast<int>(point.sensors.size()));
      const BlockResult& saved = shards.blocks[static_cast<std::size_t>(b)];
      if (kIntegrationStudies.count(study)) {
        ExpectWithinConvergence(SummaryOf(config, saved.accumulator),
                                SummaryOf(config, WithoutMaxima(computed.accumulator)));
      } else {
        EXPECT_EQ(saved.accumulator, WithoutMaxima(computed.accumulator))
            << "block " << b;
      }
      EXPECT_TRUE(SameRecords(saved.records, computed.records)) << "block " << b;
    }
    const BlockResult sent = DecodeBlockResult(ReadFile(kRoot / study / "block_0.bin"));
    EXPECT_EQ(sent.accumulator, shards.blocks[0].accumulator);
    EXPECT_TRUE(SameRecords(sent.records, shards.blocks[0].records));
  }
}

// A checkpoint holds the blocks before its interruption as this engine computes them,
// merged in block order (release 0.1 merged them field by field: the population's
// holds three blocks), and its summary rows are those its interrupted run wrote.
TEST(PreviousRelease, ItsCheckpointsHoldTheStateTheirRunsComputed) {
  for (const char* study : kInterruptedStudies) {
    SCOPED_TRACE(study);
    const Checkpoint checkpoint =
        ReadCheckpoint(kRoot / "interrupted" / study / "checkpoint.json");
    const StudyConfig config =
        LoadStudyConfig((kRoot / "studies" / (std::string(study) + ".yaml")).string());
    const StudyBlocks plan =
        MakeStudyBlocks(StudyPoints(config), checkpoint.fingerprint.block_size);
    std::vector<StudyAccumulator> merged(checkpoint.state.points.size());
    for (std::int64_t b = 0; b < checkpoint.state.next_block; ++b) {
      const BlockSchedule::Block block = plan.schedule.at(b);
      merged[block.point].Merge(
          RunBlock(plan.plan[block.point], block.begin, block.end).accumulator);
    }
    ASSERT_EQ(merged.size(), 1u);
    if (kIntegrationStudies.count(study)) {
      ExpectWithinConvergence(SummaryOf(config, checkpoint.state.points[0]),
                              SummaryOf(config, WithoutMaxima(merged[0])));
    } else {
      EXPECT_EQ(checkpoint.state.points[0], WithoutMaxima(merged[0]));
    }
    EXPECT_EQ(SummaryOf(config, checkpoint.state.points[0]),
              WithEmptyMaxima(ReadFile(kRoot / "interrupted" / study / "summary.csv")));
  }
}

}  // namespace
}  // namespace mpcal::experiments::testing
