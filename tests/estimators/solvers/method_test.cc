// SPDX-License-Identifier: BSD-3-Clause
// The methods' names and the dispatch to their solvers (method.h).
#include "estimators/solvers/method.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr Method kMethods[] = {Method::kSixPosition, Method::kKnownOrientationLsq,
                               Method::kNorm};
constexpr Reference kReferences[] = {Reference::kGravity, Reference::kTurntableRate};

TEST(MethodName, IsThePapersName) {
  for (const Reference r : kReferences) {
    EXPECT_EQ(MethodName(Method::kSixPosition, r), "spm");
    EXPECT_EQ(MethodName(Method::kKnownOrientationLsq, r), "mspm");
  }
  EXPECT_EQ(MethodName(Method::kNorm, Reference::kGravity), "mpm");
  EXPECT_EQ(MethodName(Method::kNorm, Reference::kTurntableRate), "mmpm");
  EXPECT_EQ(MethodName(Method::kNorm), "mpm");  // gravity by default
}

TEST(ParseMethodName, RoundTripsEveryMethodAndReference) {
  for (const Reference r : kReferences) {
    for (const Method m : kMethods) {
      const std::optional<Method> parsed = ParseMethodName(MethodName(m, r), r);
      ASSERT_TRUE(parsed.has_value()) << MethodName(m, r);
      EXPECT_EQ(*parsed, m) << MethodName(m, r);
    }
  }
}

// The norm method's name belongs to its reference: "mpm" is gravity, "mmpm" the
// turntable; SPM and MSPM are the same names under either.
TEST(ParseMethodName, TheNormMethodsNameDependsOnTheReference) {
  EXPECT_EQ(ParseMethodName("mpm", Reference::kGravity), Method::kNorm);
  EXPECT_EQ(ParseMethodName("mpm", Reference::kTurntableRate), std::nullopt);
  EXPECT_EQ(ParseMethodName("mmpm", Reference::kTurntableRate), Method::kNorm);
  EXPECT_EQ(ParseMethodName("mmpm", Reference::kGravity), std::nullopt);
}

TEST(ParseMethodName, OtherTextIsEmpty) {
  for (const Reference r : kReferences) {
    for (const std::string_view text :
         {"", "SPM", "Mpm", "spm ", " mspm", "mspm\n", "sp", "spmm", "norm", "gh",
          "six_position", "unknown"}) {
      EXPECT_EQ(ParseMethodName(text, r), std::nullopt) << '"' << text << '"';
    }
  }
}

void ExpectSameBits(const Estimate& a, const Estimate& b, std::string_view name) {
  EXPECT_EQ(a.status, b.status) << name;
  EXPECT_EQ(a.xi, b.xi) << name;
  EXPECT_EQ(a.covariance, b.covariance) << name;
  EXPECT_EQ(a.estimated, b.estimated) << name;
  EXPECT_EQ(a.iterations, b.iterations) << name;
  EXPECT_EQ(a.final_correction, b.final_correction) << name;
  EXPECT_EQ(a.message, b.message) << name;
}

bool Differ(const Estimate& a, const Estimate& b) {
  return a.xi != b.xi || a.covariance != b.covariance || a.estimated != b.estimated ||
         a.iterations != b.iterations;
}

// On one noise-free cube26 design (th != 0, so SPM, which leaves th at 0, differs
// from the others), Calibrate gives every bit of the solver it names, and the three
// solvers' results differ, so a wrong dispatch would show.
TEST(Calibrate, DispatchesToEachSolver) {
  const auto obs =
      NoiseFreeObservations(LargeErrorAccelerometer(), Cube26Directions(), kGravity);
  const Estimate spm = SolveSixPosition(obs, kGravity);
  const Estimate mspm = SolveKnownOrientationLsq(obs, kGravity);
  const Estimate norm = SolveGaussHelmertNorm(obs, kGravity);
  ASSERT_TRUE(spm.ok() && mspm.ok() && norm.ok());
  EXPECT_TRUE(Differ(spm, mspm));
  EXPECT_TRUE(Differ(spm, norm));
  EXPECT_TRUE(Differ(mspm, norm));
  ExpectSameBits(Calibrate(Method::kSixPosition, obs, kGravity), spm, "spm");
  ExpectSameBits(Calibrate(Method::kKnownOrientationLsq, obs, kGravity), mspm, "mspm");
  ExpectSameBits(Calibrate(Method::kNorm, obs, kGravity), norm, "norm");
}

// The options reach the norm solver: one iteration stops it short.
TEST(Calibrate, PassesTheOptionsToTheNormSolver) {
  const auto obs = Cube26WithOneEdgeOff(LargeErrorAccelerometer(), kGravity);
  const GaussHelmertOptions one_step{.max_iterations = 1};
  const Estimate direct = SolveGaussHelmertNorm(obs, kGravity, one_step);
  ASSERT_EQ(direct.status, Status::kMaxIterations);
  ExpectSameBits(Calibrate(Method::kNorm, obs, kGravity, one_step), direct, "norm");
  ExpectInvalidArgument(
      [&] { Calibrate(Method::kNorm, obs, kGravity, {.max_iterations = 0}); },
      "GaussHelmertOptions.max_iterations");
}

}  // namespace
}  // namespace mpcal::estimators::testing
