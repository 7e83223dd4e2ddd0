// SPDX-License-Identifier: BSD-3-Clause
// The design searches of design_search.h. This file also covers design_objective.cc
// (the objective, the cap, validation: through OptimizeDesign) and design_subset.cc
// (SelectDesignSubset), which implement that header and have no tests of their own.
#include "estimators/design/design_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "estimators/design/design_scores.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr int kSamples = 4100;                // [Paper]
constexpr double kSigma = 4.7e-3 * kGravity;  // ADIS16354 accelerometer noise

DesignProblem AccelProblem(Method method, DesignCriterion criterion, int count) {
  DesignProblem p;
  p.method = method;
  p.criterion = criterion;
  p.count = count;
  p.K = kGravity;
  p.sigma = kSigma;
  p.samples_per_position = kSamples;
  return p;
}

// Few starts keep the suite fast; the unrestricted searches converge from the first.
DesignSearchOptions FewStarts(int starts) {
  DesignSearchOptions o;
  o.starts = starts;
  return o;
}

double Criterion(const DesignProblem& p, const std::vector<Eigen::Vector3d>& directions) {
  const DesignScores s = ScoreDesign(
      p.method, p.truth, Design{directions, p.K, p.sigma, p.samples_per_position});
  return p.criterion == DesignCriterion::kA ? s.criteria.value().a : s.criteria.value().d;
}

// (c K / s)^2 with the default c = 1e-3: the unit of the scaled information.
double Unit(const DesignProblem& p) {
  return std::pow(1e-3 * p.K, 2) * p.samples_per_position / (p.sigma * p.sigma);
}

// --- Bounds over all n-point designs at the ideal sensor ----------------------------
//
// If a group of signed permutation matrices P_g of xi maps the information of any
// design to P_g J P_g^T (the design rotated by g), the average over the group J_bar
// has A(J_bar) <= A(J) and D(J_bar) >= D(J) (A convex, ln det concave, both
// invariant under J -> P J P^T) [Pukelsheim2006, Ch. 13]: the best invariant
// information bounds every design.
//
// Norm (MPM): the 48 sign flips and axis permutations act so (m(u) of
// design_scores_test.cc is permuted, up to signs). The invariant information has
// eigenvalues (cK/s)^2 x {n/3 (x4), x/6 (x2), (2n - x)/18 (x3)}, x = 3S - n in
// [0, 2n] (S = sum u_k^4). Minimising 9A = 12/n + 12/x + 54/(2n - x) over x gives
// x / (2n - x) = sqrt(12/54) and
//   A >= (5 + 2 sqrt 2) / n / (cK/s)^2;
// maximising 2 ln x + 3 ln(2n - x) gives x = 4n/5 and
//   D <= (cK/s)^2 n (4 / (81 * 15^5))^(1/9).
double NormBound(const DesignProblem& p) {
  const double n = p.count;
  return p.criterion == DesignCriterion::kA
             ? (5.0 + 2.0 * std::sqrt(2.0)) / n / Unit(p)
             : Unit(p) * n * std::pow(4.0 / (81.0 * std::pow(15.0, 5)), 1.0 / 9.0);
}

// Known orientation (MSPM): the lower-triangular T is not invariant under axis
// permutations (x enters three regressors), only under the 8 sign flips. With the
// rows of design_scores_test.cc the invariant information is
//   (cK/s)^2 diag(X, Y, Z, n, n, n, X, X, Y),  X = sum u_x^2, Y, Z alike, X + Y + Z = n,
// so 9A (cK/s)^2 = 3/n + 3/X + 2/Y + 1/Z >= (3 + (sqrt 3 + sqrt 2 + 1)^2) / n
// (Cauchy-Schwarz, at X : Y : Z = sqrt 3 : sqrt 2 : 1), and
// det = n^3 X^3 Y^2 Z <= n^3 (n/2)^3 (n/3)^2 (n/6): D <= (cK/s)^2 n / 432^(1/9).
double KnownOrientationBound(const DesignProblem& p) {
  const double n = p.count;
  const double root_sum = std::sqrt(3.0) + std::sqrt(2.0) + 1.0;
  return p.criterion == DesignCriterion::kA
             ? (3.0 + root_sum * root_sum) / (9.0 * n) / Unit(p)
             : Unit(p) * n / std::pow(432.0, 1.0 / 9.0);
}

// "at least as good as `reference`", signed so that > 0 is better, relative.
double Gain(const DesignProblem& p, double value, double reference) {
  return p.criterion == DesignCriterion::kA ? (reference - value) / reference
                                            : (value - reference) / reference;
}

// The bounds are exact; the computed criteria carry ~1e-13 of rounding (1e-10). The
// descent stops once a step gains < tolerance = 1e-10 relative; at a linear rate
// rho that leaves ~1e-10 / (1 - rho): 1e-6 allows rho up to 0.9999 (~3e-12 seen).
// cube26 is 2.4e-3 (A) and 3.5e-3 (D) from the norm bound, 4.0e-2 and 5.6e-2 from the
// known-orientation one: the search must be strictly better by most of that.
TEST(DesignSearchTest, TwentySixDirectionsReachTheBoundAndBeatCube26) {
  for (const Method method : {Method::kNorm, Method::kKnownOrientationLsq}) {
    for (const DesignCriterion criterion : {DesignCriterion::kA, DesignCriterion::kD}) {
      const DesignProblem p = AccelProblem(method, criterion, 26);
      const DesignSearchResult r = OptimizeDesign(p, FewStarts(2));
      const std::string what = std::string(MethodName(method)) +
                               (criterion == DesignCriterion::kA ? " A" : " D");
      ASSERT_TRUE(r.criterion.has_value()) << what;
      ASSERT_EQ(r.directions.size(), 26u);
      EXPECT_GT(r.iterations, 0) << what;
      const double bound =
          method == Method::kNorm ? NormBound(p) : KnownOrientationBound(p);
      EXPECT_GE(Gain(p, bound, *r.criterion), -1e-10) << what << ": beyond the bound";
      EXPECT_LT(Gain(p, bound, *r.criterion), 1e-6) << what << ": not at the bound";
      const double cube26 = Criterion(p, Cube26Directions());
      EXPECT_GT(Gain(p, *r.criterion, cube26), method == Method::kNorm ? 2e-3 : 3e-2)
          << what;
      EXPECT_EQ(*r.criterion, Criterion(p, r.directions)) << what;
    }
  }
}

// --- Restricted tilt ------------------------------------------------------------------

// The Fibonacci lattice of the cap u_z >= cos(t), built here from its definition
// (z_i = 1 - (1 - cos t)(i + 1/2)/N, azimuth i pi (3 - sqrt 5)): the search's first
// start, which its descent can only improve.
std::vector<Eigen::Vector3d> CapLattice(int n, double max_tilt_deg) {
  const double c = std::cos(max_tilt_deg * std::numbers::pi / 180.0);
  std::vector<Eigen::Vector3d> u;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (1.0 - c) * (i + 0.5) / n;
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const double rho = std::sqrt(1.0 - z * z);
    u.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return u;
}

// A search at a given truth reports the scores at that truth (the large errors of
// test_designs.h move the criteria by a few per cent from the ideal sensor's).
TEST(DesignSearchTest, SearchAtAGivenTruthScoresAtThatTruth) {
  DesignProblem p = AccelProblem(Method::kNorm, DesignCriterion::kD, 14);
  p.truth = LargeErrorAccelerometer();
  const DesignSearchResult r = OptimizeDesign(p, FewStarts(1));
  ASSERT_TRUE(r.criterion.has_value());
  EXPECT_EQ(*r.criterion, Criterion(p, r.directions));
  DesignProblem ideal = p;
  ideal.truth = CalibrationModel();
  EXPECT_NE(*r.criterion, Criterion(ideal, r.directions));
  EXPECT_GT(Gain(p, *r.criterion, Criterion(p, CapLattice(14, 180.0))), 0.0);
}

// Every direction within max_tilt_deg of +z: u_z >= cos(t), with 1e-12 for the
// rounding of a rim point (cos t, sin t h) and of the cosine itself.
TEST(DesignSearchTest, TiltRestrictionIsRespected) {
  for (const double tilt : {90.0, 45.0}) {
    for (const Method method : {Method::kNorm, Method::kKnownOrientationLsq}) {
      DesignProblem p = AccelProblem(method, DesignCriterion::kA, 26);
      p.max_tilt_deg = tilt;
      const DesignSearchResult r = OptimizeDesign(p, FewStarts(2));
      ASSERT_TRUE(r.criterion.has_value()) << tilt;
      const double cos_tilt = std::cos(tilt * std::numbers::pi / 180.0);
      for (const Eigen::Vector3d& u : r.directions) {
        EXPECT_GE(u.z(), cos_tilt - 1e-12) << tilt << " deg: " << u.transpose();
        EXPECT_NEAR(u.norm(), 1.0, 1e-15);
      }
      EXPECT_GT(Gain(p, *r.criterion, Criterion(p, CapLattice(26, tilt))), 0.0) << tilt;
    }
  }
}

// --- Subsets ---------------------------------------------------------------------------

// cube26's own directions, N = 14: 14 distinct members, strictly better than the
// first 14 (faces + 8 edges). Fedorov's stopping rule, checked independently with
// ScoreDesign (the explicit-Fisher route, not the search's Gauss-Helmert one): no
// single swap is better. Exchange finds a local optimum only; the global one, by a
// search of all C(26, 14) = 9657700 subsets outside the suite, is cube14 (faces +
// corners) for A and D, which the default 32 starts reach and 2 starts (A) do not.
TEST(DesignSearchTest, SubsetOfCube26IsExchangeOptimal) {
  const std::vector<Eigen::Vector3d> all = Cube26Directions();
  for (const DesignCriterion criterion : {DesignCriterion::kA, DesignCriterion::kD}) {
    const DesignProblem p = AccelProblem(Method::kNorm, criterion, 14);
    const DesignSearchResult r = SelectDesignSubset(p, all, FewStarts(2));
    ASSERT_EQ(r.indices.size(), 14u);
    EXPECT_EQ(std::set<int>(r.indices.begin(), r.indices.end()).size(), 14u);
    for (std::size_t k = 0; k < r.indices.size(); ++k) {
      ASSERT_GE(r.indices[k], 0);
      ASSERT_LT(r.indices[k], 26);
      EXPECT_EQ(r.directions[k], all[r.indices[k]]);
    }
    const std::vector<Eigen::Vector3d> first14(all.begin(), all.begin() + 14);
    ASSERT_TRUE(r.criterion.has_value());
    EXPECT_GT(Gain(p, *r.criterion, Criterion(p, first14)), 0.0);
    const std::set<int> members(r.indices.begin(), r.indices.end());
    for (std::size_t out = 0; out < r.directions.size(); ++out) {
      for (int in = 0; in < 26; ++in) {
        if (members.count(in)) continue;
        std::vector<Eigen::Vector3d> swapped = r.directions;
        swapped[out] = all[in];
        EXPECT_LE(Gain(p, Criterion(p, swapped), *r.criterion), 1e-12)
            << out << " " << in;
      }
    }
  }
}

// With max_tilt_deg = 90 only cube26's 17 directions with u_z >= 0 are reachable.
TEST(DesignSearchTest, SubsetRespectsTheTilt) {
  DesignProblem p = AccelProblem(Method::kNorm, DesignCriterion::kD, 12);
  p.max_tilt_deg = 90.0;
  const DesignSearchResult r = SelectDesignSubset(p, Cube26Directions(), FewStarts(2));
  ASSERT_EQ(r.directions.size(), 12u);
  for (const Eigen::Vector3d& u : r.directions) EXPECT_GE(u.z(), 0.0) << u.transpose();
  p.count = 17;
  EXPECT_EQ(SelectDesignSubset(p, Cube26Directions(), FewStarts(1)).indices.size(), 17u);
}

// --- Determinism
// ------------------------------------------------------------------------

TEST(DesignSearchTest, SameInputsGiveTheSameBits) {
  DesignProblem p = AccelProblem(Method::kNorm, DesignCriterion::kA, 14);
  p.max_tilt_deg = 60.0;
  const DesignSearchResult a = OptimizeDesign(p, FewStarts(3));
  const DesignSearchResult b = OptimizeDesign(p, FewStarts(3));
  EXPECT_EQ(a.directions, b.directions);
  EXPECT_EQ(a.criterion, b.criterion);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.best_start, b.best_start);
  p.max_tilt_deg = 90.0;  // 17 of cube26's directions reachable
  const DesignSearchResult c = SelectDesignSubset(p, Cube26Directions(), FewStarts(3));
  const DesignSearchResult d = SelectDesignSubset(p, Cube26Directions(), FewStarts(3));
  EXPECT_EQ(c.indices, d.indices);
  EXPECT_EQ(c.criterion, d.criterion);
}

// --- Preconditions
// -----------------------------------------------------------------------

TEST(DesignSearchTest, BadProblemsThrowNamingTheField) {
  const DesignProblem good = AccelProblem(Method::kNorm, DesignCriterion::kA, 12);
  const auto both = [](const DesignProblem& p, const DesignSearchOptions& o) {
    return std::vector<std::function<void()>>{
        [=] { OptimizeDesign(p, o); },
        [=] { SelectDesignSubset(p, Cube26Directions(), o); }};
  };
  const auto expect = [&](const DesignProblem& p, const DesignSearchOptions& o,
                          const std::string& field) {
    for (const auto& call : both(p, o)) ExpectInvalidArgument(call, field);
  };
  DesignProblem p = good;
  p.method = Method::kSixPosition;
  expect(p, {}, "method");
  p = good;
  p.count = 0;
  expect(p, {}, "count");
  p = good;
  p.K = -1.0;
  expect(p, {}, "DesignProblem.K");
  p = good;
  p.sigma = std::numeric_limits<double>::quiet_NaN();
  expect(p, {}, "DesignProblem.sigma");
  p = good;
  p.samples_per_position = 0;
  expect(p, {}, "samples_per_position");
  for (const double tilt : {0.0, 180.5, std::numeric_limits<double>::infinity()}) {
    p = good;
    p.max_tilt_deg = tilt;
    expect(p, {}, "max_tilt_deg");
  }
  DesignSearchOptions o;
  o.starts = 0;
  expect(good, o, "starts");
  o = {};
  o.max_iterations = 0;
  expect(good, o, "max_iterations");
  o = {};
  o.tolerance = 0.0;
  expect(good, o, "tolerance");
}

TEST(DesignSearchTest, BadCandidatesThrowNamingTheIndex) {
  DesignProblem p = AccelProblem(Method::kNorm, DesignCriterion::kA, 27);
  ExpectInvalidArgument([&] { SelectDesignSubset(p, Cube26Directions()); }, "count");
  p.count = 10;
  std::vector<Eigen::Vector3d> candidates = Cube26Directions();
  candidates[2] *= 1.1;
  ExpectInvalidArgument([&] { SelectDesignSubset(p, candidates); }, "candidates[2]");
}

}  // namespace
}  // namespace mpcal::estimators::testing
