// SPDX-License-Identifier: BSD-3-Clause
// The preconditions shared by the methods (observation_checks.h): each violation is
// a failed Estimate (kInvalidInput) whose message names the position and the value.
#include "estimators/internal/observation_checks.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "estimators/base/number_text.h"
#include "estimators/model/unit_vector.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr ObservationRequirements kWithDirections{.min_positions = 6,
                                                  .need_directions = true};

std::vector<StaticObservation> Valid() {
  return NoiseFreeObservations(Table1Accelerometer(), Cube26Directions(), kGravity);
}

// Expects kInvalidInput with a message containing every one of `parts`.
void ExpectInvalid(const std::vector<StaticObservation>& obs, double K,
                   const ObservationRequirements& needs,
                   const std::vector<std::string>& parts) {
  const std::optional<Estimate> bad = CheckObservations(obs, K, needs);
  ASSERT_TRUE(bad.has_value()) << parts.front();
  EXPECT_EQ(bad->status, Status::kInvalidInput);
  for (const std::string& part : parts) {
    EXPECT_NE(bad->message.find(part), std::string::npos)
        << "'" << part << "' not in: " << bad->message;
  }
}

TEST(CheckObservations, AcceptsValidData) {
  EXPECT_EQ(CheckObservations(Valid(), kGravity, kWithDirections), std::nullopt);
  auto obs = Valid();
  for (StaticObservation& o : obs) o.direction.reset();  // not needed by the norm methods
  EXPECT_EQ(CheckObservations(obs, kGravity, {.min_positions = 26}), std::nullopt);
}

TEST(CheckObservations, NonFiniteMeanNamesThePositionAndValue) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    auto obs = Valid();
    obs[3].mean.y() = bad;
    ExpectInvalid(
        obs, kGravity, {},
        {"position 3:", "mean reading " + VectorText(obs[3].mean) + " is not finite"});
  }
}

TEST(CheckObservations, SampleCountBelowOneNamesPositionAndValue) {
  for (const int bad : {0, -4}) {
    auto obs = Valid();
    obs[25].sample_count = bad;
    ExpectInvalid(obs, kGravity, {},
                  {"position 25:", "sample_count " + std::to_string(bad), ">= 1"});
  }
}

// Values whose shortest text has at most six digits, as the messages print them.
TEST(CheckObservations, BadSigmaNamesPositionAndValue) {
  for (const auto& [bad, text] : std::vector<std::pair<double, std::string>>{
           {0.0, "0"}, {-0.25, "-0.25"}, {kNaN, "nan"}, {kInf, "inf"}, {-kInf, "-inf"}}) {
    auto obs = Valid();
    obs[12].sigma = bad;
    ExpectInvalid(obs, kGravity, {},
                  {"position 12:", "sigma " + text + " must be finite and > 0"});
  }
}

TEST(CheckObservations, MissingDirectionNamesThePositionWhenNeeded) {
  auto obs = Valid();
  obs[4].direction.reset();
  ExpectInvalid(obs, kGravity, kWithDirections, {"position 4:", "known direction"});
  EXPECT_EQ(CheckObservations(obs, kGravity, {}), std::nullopt);
}

// The tolerance is IsUnitVector's: 0.5 of it in, 2 of it out (unit_vector_test.cc).
TEST(CheckObservations, NonUnitDirectionNamesThePositionAndTheTolerance) {
  auto obs = Valid();
  obs[9].direction = *obs[9].direction * (1.0 + 0.5 * kUnitVectorTolerance);
  EXPECT_EQ(CheckObservations(obs, kGravity, kWithDirections), std::nullopt);
  for (const double scale : {1.0 + 2.0 * kUnitVectorTolerance, 0.0, kNaN}) {
    auto bad = Valid();
    bad[9].direction = *bad[9].direction * scale;
    ExpectInvalid(
        bad, kGravity, kWithDirections,
        {"position 9:", "finite unit vector", NumberText(kUnitVectorTolerance)});
  }
}

TEST(CheckObservations, TooFewPositionsNamesTheCountAndTheNeed) {
  const auto obs =
      NoiseFreeObservations(Table1Accelerometer(), FaceDirections(), kGravity);
  ExpectInvalid(obs, kGravity, {.min_positions = 10},
                {"6 positions given", "at least 10"});
  ExpectInvalid({}, kGravity, {.min_positions = 1}, {"0 positions given", "at least 1"});
  EXPECT_EQ(CheckObservations(obs, kGravity, {.min_positions = 6}), std::nullopt);
}

TEST(CheckObservations, BadReferenceNamesTheValue) {
  for (const auto& [bad, text] : std::vector<std::pair<double, std::string>>{
           {0.0, "0"}, {-9.5, "-9.5"}, {kNaN, "nan"}, {kInf, "inf"}, {-kInf, "-inf"}}) {
    ExpectInvalid(Valid(), bad, {},
                  {"reference magnitude K = " + text, "must be finite and > 0"});
  }
}

// The checks run in a fixed order (K, count, then positions in order), so the
// message names the first problem.
TEST(CheckObservations, NamesTheFirstProblem) {
  auto obs = Valid();
  obs[20].sigma = -1.0;
  obs[5].sample_count = 0;
  ExpectInvalid(obs, kGravity, {}, {"position 5:"});
  ExpectInvalid(obs, -1.0, {}, {"reference magnitude"});
  ExpectInvalid(obs, kGravity, {.min_positions = 30}, {"at least 30"});
}

}  // namespace
}  // namespace mpcal::estimators::testing
