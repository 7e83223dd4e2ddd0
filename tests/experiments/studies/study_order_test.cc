// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/study_order.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "estimators/base/config_error.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/order_report.h"
#include "sim/position_set.h"
#include "tests/experiments/test_files.h"

namespace mpcal::experiments::testing {
namespace {

// Six faces, known orientation (MSPM estimates all nine from them), under drift: 6! =
// 720 orders, few enough to try every one.
std::string DriftStudy(std::string_view noise) {
  return Concat({R"(study: monte_carlo
name: order
trials: 100
seed: 3
noise_generation: aggregate
positions: six
samples_per_position: 200
sample_rate_hz: 100.0
transition_s: 5.0
accelerometer:
  method: mspm
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise: )",
                 noise, "\n"});
}
constexpr char kDrift[] =
    "{ white_sigma_mg: 4.7, bias_instability_mg: 0.5, bias_instability_tau_s: 20.0, "
    "random_walk_mg_per_sqrt_s: 0.05 }";

std::vector<int> Identity(int n) {
  std::vector<int> p(static_cast<std::size_t>(n));
  std::iota(p.begin(), p.end(), 0);
  return p;
}

// J of `order` for a one-sensor study: its B over that of the listed order.
double J(const StudyConfig& c, std::span<const int> order) {
  return MeanRelativeFullNoiseBounds(c, order)[0] /
         MeanRelativeFullNoiseBounds(c, Identity(6))[0];
}

TEST(StudyOrder, SearchedOrderIsASwapOptimumNoBetterThanBruteForce) {
  const StudyConfig c = ParseStudyConfig(DriftStudy(kDrift), "<test>");
  std::vector<int> p = Identity(6);
  double least = std::numeric_limits<double>::infinity(), most = 0.0;
  do {
    least = std::min(least, J(c, p));
    most = std::max(most, J(c, p));
  } while (std::next_permutation(p.begin(), p.end()));
  ASSERT_GT(most / least, 1.01);  // under this drift the order matters

  const SetOrder r = SearchStudyOrder(c, {.random_orders = 10});
  EXPECT_EQ(r.search.listed.value, 1.0);
  EXPECT_LE(r.search.searched.value, 1.0);
  EXPECT_GE(r.search.searched.value, least);
  EXPECT_EQ(r.search.searched.value, J(c, r.search.searched.order));
  EXPECT_EQ(r.searched_bounds, MeanRelativeFullNoiseBounds(c, r.search.searched.order));
  ASSERT_EQ(r.random_bounds.size(), 10u);
  for (std::size_t k = 0; k < r.random_bounds.size(); ++k) {
    EXPECT_EQ(r.search.random[k].value, J(c, r.search.random[k].order));
    EXPECT_EQ(r.random_bounds[k],
              MeanRelativeFullNoiseBounds(c, r.search.random[k].order));
  }
  // The searched directions are the set's, in the searched order.
  const sim::PositionSet six = sim::MakePositionSet("six");
  ASSERT_EQ(r.searched_directions.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(r.searched_directions[k],
              six.directions[static_cast<std::size_t>(r.search.searched.order[k])]);
  }
}

TEST(StudyOrder, UnderWhiteNoiseTheOrderDoesNotMatter) {
  const StudyConfig c = ParseStudyConfig(DriftStudy("{ white_sigma_mg: 4.7 }"), "<test>");
  std::vector<int> p = Identity(6);
  do {
    // The information is a sum over the positions, the same in any order up to the
    // rounding of the sum (a few eps) carried through the bound's inverse (times the
    // information's condition number): far below 1e-9.
    EXPECT_NEAR(J(c, p), 1.0, 1e-9);
  } while (std::next_permutation(p.begin(), p.end()));
}

TEST(StudyOrder, EqualTimeDwellsShareTheStudysTime) {
  const StudyConfig c = ParseStudyConfig(DriftStudy(kDrift), "<test>");
  // 6 positions x (200 samples / 100 Hz + 5 s) = 42 s.
  EXPECT_EQ(StudyTotalTime(c), 42.0);
  EXPECT_EQ(EqualTimeSamples(42.0, 6, 100.0, 5.0), 200);
  EXPECT_EQ(EqualTimeSamples(42.0, 3, 100.0, 5.0), 900);    // (14 - 5) s
  EXPECT_EQ(EqualTimeSamples(42.0, 14, 100.0, 5.0), -200);  // (3 - 5) s: none
  const std::vector<SetOrder> sets =
      SearchEqualTimeOrders(c, {"six", "cube14", "corners8"}, {.random_orders = 5});
  ASSERT_EQ(sets.size(), 2u);  // cube14 cannot dwell at all in 42 s
  EXPECT_EQ(sets[0].positions, "six");
  EXPECT_EQ(sets[0].samples_per_position, 200);
  EXPECT_TRUE(sets[0].search.random.empty());
  EXPECT_EQ(sets[1].positions, "corners8");
  EXPECT_EQ(sets[1].count, 8);
  EXPECT_EQ(sets[1].samples_per_position, EqualTimeSamples(42.0, 8, 100.0, 5.0));
  // The study's own set at its own N is the study's search.
  const SetOrder own = SearchStudyOrder(c, {.random_orders = 0});
  EXPECT_EQ(sets[0].search.searched.order, own.search.searched.order);
  EXPECT_EQ(sets[0].searched_bounds, own.searched_bounds);
}

TEST(StudyOrder, RefusesWhatItCannotSearch) {
  const std::string sweep =
      Concat({"study: sample_size_sweep\nname: s\ntrials: 10\nseed: 1\nnoise_generation: "
              "aggregate\npositions: six\n"
              "samples_per_position: [100, 200]\nsample_rate_hz: 100.0\n"
              "accelerometer:\n  method: mspm\n  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]\n"
              "  bias_mg: [2.0, 2.0, 2.0]\n  nonorthogonality_deg: [0.05, 0.05, 0.05]\n"
              "  noise: { white_sigma_mg: 4.7 }\n"});
  EXPECT_THROW(SearchStudyOrder(ParseStudyConfig(sweep, "<test>"), {}), ConfigError);
  // A true value of 0 has no relative bound: the mean over the nine is undefined.
  const StudyConfig zero =
      ParseStudyConfig(DriftStudy(kDrift), "<test>", {"accelerometer.bias_mg=[0, 2, 2]"});
  try {
    SearchStudyOrder(zero, {});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("accelerometer bias x"), std::string::npos)
        << e.what();
  }
  const StudyConfig c = ParseStudyConfig(DriftStudy(kDrift), "<test>");
  EXPECT_THROW(SearchEqualTimeOrders(c, {"no_such_set"}, {}), ConfigError);
}

TEST(RunStudyOrder, WritesItsTablesTheSameBytesEveryTimeAndNothingWithoutAFolder) {
  const StudyConfig c = ParseStudyConfig(DriftStudy(kDrift), "<test>");
  const auto a = FreshTempDir("order_a"), b = FreshTempDir("order_b");
  StudyOrderOptions options{.search = {.random_orders = 4},
                            .equal_time = {"six", "corners8"},
                            .out_dir = a.path(),
                            .command_line = "mpcal order test",
                            .study_source = ""};
  RunStudyOrder(c, options);
  options.out_dir = b.path();
  RunStudyOrder(c, options);
  for (const char* file :
       {"orders.csv", "best_order_six.csv", "equal_time.csv", "order_six_200.csv"}) {
    const std::string text = ReadFile(a / file);
    EXPECT_FALSE(text.empty()) << file;
    EXPECT_EQ(text, ReadFile(b / file)) << file;
  }
  // The manifests too, but for the digest of monte_carlo.txt (below).
  nlohmann::json manifest_a = nlohmann::json::parse(ReadFile(a / "manifest.json"));
  nlohmann::json manifest_b = nlohmann::json::parse(ReadFile(b / "manifest.json"));
  EXPECT_EQ(manifest_a["outputs"].size(), 6u);
  manifest_a["outputs"].erase("monte_carlo.txt");
  manifest_b["outputs"].erase("monte_carlo.txt");
  EXPECT_EQ(manifest_a, manifest_b);
  // monte_carlo.txt names the order files by their path in the folder.
  std::string designs_b = ReadFile(b / "monte_carlo.txt");
  for (std::size_t at = designs_b.find(b.string()); at != std::string::npos;
       at = designs_b.find(b.string())) {
    designs_b.replace(at, b.string().size(), a.string());
  }
  EXPECT_EQ(ReadFile(a / "monte_carlo.txt"), designs_b);
  // listed + 4 random + searched, one row each for the one sensor, and the header.
  EXPECT_EQ(Lines(ReadFile(a / "orders.csv")).size(), 1u + 6u);
  const sim::PositionSet best =
      sim::ReadPositionSetCsv((a / "best_order_six.csv").string());
  const SetOrder searched = SearchStudyOrder(c, {.random_orders = 4});
  ASSERT_EQ(best.directions.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR((best.directions[k] - searched.searched_directions[k]).norm(), 0.0, 1e-8);
  }
  // The listed set first, then its searched order; then corners8, if its searched
  // order has the least bound at equal time for the sensor.
  const std::vector<std::string> designs = Lines(ReadFile(a / "monte_carlo.txt"));
  ASSERT_GE(designs.size(), 2u);
  EXPECT_EQ(designs[0],
            "positions=six\tsamples_per_position=200\treference: six as listed");
  EXPECT_EQ(designs[1].substr(0, designs[1].find('\t')),
            "positions=" + (a / "best_order_six.csv").string());

  // Without a folder: nothing written, not even into the current one.
  const auto here = FreshTempDir("order_here");
  std::filesystem::create_directories(here.path());
  const std::filesystem::path was = std::filesystem::current_path();
  std::filesystem::current_path(here.path());
  options.out_dir.clear();
  const std::string text = RunStudyOrder(c, options);
  std::filesystem::current_path(was);
  EXPECT_NE(text.find("nothing written"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(here.path()));
}

}  // namespace
}  // namespace mpcal::experiments::testing
