// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/design/design_scores.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/position_set.h"
#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr int kSamples = 4100;                // [Paper]
constexpr double kSigma = 4.7e-3 * kGravity;  // ADIS16354 accelerometer noise
constexpr double kScale = 1e-3;               // the default reference fraction c

Design AccelDesign(std::vector<Eigen::Vector3d> directions) {
  return {std::move(directions), kGravity, kSigma, kSamples};
}

// The unit of the scaled information with the default scales: (c K / s)^2 with
// s^2 = sigma^2 / N; every J_s below is this times a dimensionless matrix.
double Unit(const Design& d) {
  return std::pow(kScale * d.K, 2) * d.samples_per_position / (d.sigma * d.sigma);
}

// Cube classes by index in Cube26Directions: faces [0, 6), edges [6, 18),
// corners [18, 26).
std::vector<Eigen::Vector3d> CubeClasses(bool faces, bool edges, bool corners) {
  const std::vector<Eigen::Vector3d> all = Cube26Directions();
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 26; ++i) {
    if ((i < 6 && faces) || (i >= 6 && i < 18 && edges) || (i >= 18 && corners)) {
      out.push_back(all[i]);
    }
  }
  return out;
}

// The criteria of design_scores.h from given eigenvalues (their definition).
DesignCriteria FromEigenvalues(std::vector<double> lambda) {
  std::sort(lambda.begin(), lambda.end());
  const auto p = static_cast<double>(lambda.size());
  DesignCriteria c;
  for (const double l : lambda) {
    c.log_det += std::log(l);
    c.a += 1.0 / l / p;
  }
  c.d = std::exp(c.log_det / p);
  c.e = lambda.front();
  c.condition_number = lambda.back() / lambda.front();
  return c;
}

void ExpectCriteriaNear(const DesignCriteria& actual, const DesignCriteria& expected,
                        double relative, const std::string& what) {
  EXPECT_NEAR(actual.d, expected.d, relative * expected.d) << what;
  EXPECT_NEAR(actual.log_det, expected.log_det, relative * std::abs(expected.log_det))
      << what;
  EXPECT_NEAR(actual.a, expected.a, relative * expected.a) << what;
  EXPECT_NEAR(actual.e, expected.e, relative * expected.e) << what;
  EXPECT_NEAR(actual.condition_number, expected.condition_number,
              relative * expected.condition_number)
      << what;
}

// --- Known orientation: closed form ----------------------------------------------

// MSPM, x = K u. By Eq. (4) the rows of H = dl/dxi with the scaled parameters
// (SF/c, b/(c K), th/c) are c K times
//   l_x: SF_x -> u_x, b_x -> 1
//   l_y: SF_y -> u_y, b_y -> 1, th_yz -> -u_x
//   l_z: SF_z -> u_z, b_z -> 1, th_zy -> u_x, th_zx -> -u_y
// (independent of the truth: l is linear in xi). For a set symmetric under each sign
// flip and each permutation of the axes (six, corners8, cube26), sum u = 0,
// sum u u^T = (n/3) I, so every cross product sums to 0 and
//   J_s = (cK/s)^2 diag(m, m, m, n, n, n, m, m, m),  m = n/3:
//   D = (cK/s)^2 (m^6 n^3)^(1/9), A = (6/m + 3/n) / (9 (cK/s)^2),
//   E = (cK/s)^2 m, condition n/m = 3;  std(SF) = std(th) = s/(K sqrt(m)),
//   std(b) = s / sqrt(n).
// The library sums n terms and takes the eigenvalues of a diagonal matrix: a few
// eps relative; 1e-12.
TEST(DesignScoresTest, KnownOrientationMatchesClosedForm) {
  for (const auto& directions :
       {FaceDirections(), CornerDirections(), Cube26Directions()}) {
    const Design design = AccelDesign(directions);
    const double n = static_cast<double>(directions.size());
    const double m = n / 3.0;
    const double u = Unit(design);
    const DesignScores s =
        ScoreDesign(Method::kKnownOrientationLsq, LargeErrorAccelerometer(), design);
    ASSERT_TRUE(s.identifiable());
    EXPECT_EQ(s.rank, 9);
    EXPECT_TRUE(s.unobservable.empty());
    ExpectCriteriaNear(
        *s.criteria,
        FromEigenvalues({u * m, u * m, u * m, u * n, u * n, u * n, u * m, u * m, u * m}),
        1e-12, "n = " + std::to_string(directions.size()));
    const double sd = design.sigma / std::sqrt(design.samples_per_position);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.crlb_std[kSfX + k], sd / (design.K * std::sqrt(m)), 1e-12 * sd);
      EXPECT_NEAR(s.crlb_std[kBiasX + k], sd / std::sqrt(n), 1e-12 * sd);
      EXPECT_NEAR(s.crlb_std[kThetaYz + k], sd / (design.K * std::sqrt(m)), 1e-12 * sd);
    }
  }
}

// SPM on cube26's six faces, th known: per axis the (SF_k, b_k) information is
// diag(2 K^2, 6) / s^2 (crlb_test.cc), so on the p = 6 estimated parameters
// J_s = (cK/s)^2 diag(2, 2, 2, 6, 6, 6): D = sqrt(12), A = 1/3, E = 2 (units), cond 3.
TEST(DesignScoresTest, SixPositionScoresItsSixParameters) {
  const Design design = AccelDesign(Cube26Directions());
  const double u = Unit(design);
  const DesignScores s = ScoreDesign(Method::kSixPosition, Table1Accelerometer(), design);
  ASSERT_TRUE(s.identifiable());
  EXPECT_EQ(s.rank, 6);
  EXPECT_EQ(s.estimated.count(), 6u);
  EXPECT_TRUE(s.unobservable.empty());  // th is not estimated, so not "unobservable"
  ExpectCriteriaNear(*s.criteria,
                     FromEigenvalues({2 * u, 2 * u, 2 * u, 6 * u, 6 * u, 6 * u}), 1e-12,
                     "spm");
  EXPECT_TRUE(s.scaled_fisher.bottomRows<3>().isZero(0.0));
}

// --- Norm methods: closed form at the ideal sensor ------------------------------------

// MPM at the ideal sensor: n_i = u_i, so each position adds a a^T / s^2 with a = u^T H;
// scaled, a = c K m(u),
//   m(u) = [u_x^2 u_y^2 u_z^2 | u_x u_y u_z | -u_x u_y, u_x u_z, -u_y u_z].
// For a set invariant under the 48 signed permutations (the unions of cube classes)
// every entry odd in some u_k sums to 0, and with s4(u) = sum_k u_k^4 (1 on a face,
// 1/2 on an edge, 1/3 on a corner) and S = sum_i s4(u_i):
//   SF block  alpha I + beta 1 1^T,  alpha = (3S - n)/6, beta = (n - S)/6
//   b block   (n/3) I;   th block  beta I
// (the diagonal of the SF block is S/3, since sum_{k != l} u_k^2 u_l^2 = 1 - s4).
// Eigenvalues / (cK/s)^2: n/3 (SF along 1 1 1, and b x3), alpha x2, beta x3.
// The library's route is the closed form of crlb.h (a sum of n rank-1 terms), accurate
// to ~1e-15 relative; 1e-11.
TEST(DesignScoresTest, NormAtIdealSensorMatchesClosedFormOnCubeClasses) {
  struct Case {
    const char* name;
    bool faces, edges, corners;
  };
  for (const Case& c :
       {Case{"cube26", true, true, true}, Case{"cube18", true, true, false},
        Case{"cube14", true, false, true}, Case{"cube20", false, true, true},
        Case{"edges12", false, true, false}}) {
    const Design design = AccelDesign(CubeClasses(c.faces, c.edges, c.corners));
    const double n = static_cast<double>(design.directions.size());
    const double S =
        (c.faces ? 6.0 : 0.0) + (c.edges ? 12.0 / 2 : 0.0) + (c.corners ? 8.0 / 3 : 0.0);
    const double u = Unit(design);
    const double alpha = u * (3 * S - n) / 6, beta = u * (n - S) / 6, third = u * n / 3;
    const DesignScores s = ScoreDesign(Method::kNorm, CalibrationModel(), design);
    ASSERT_TRUE(s.identifiable()) << c.name;
    ExpectCriteriaNear(
        *s.criteria,
        FromEigenvalues({third, third, third, third, alpha, alpha, beta, beta, beta}),
        1e-11, c.name);
  }
}

// --- Norm methods at a truth: against a finite-difference information
// --------------------

// The Gauss-Helmert information sum_i A_i^T A_i / (s^2 B_i B_i^T) (crlb.h: the closed
// form ScoreDesign uses, equal to the explicit one), with A = dF/dxi and B = dF/dl of
//   F(l, xi) = |T(xi)^-1 (l - b)|^2 - K^2        [Paper, Eq. (5)]
// by central differences of F alone (h = cbrt(eps) max(1, |x|)), not the library's
// analytic LinearizeNormCondition.
ParamMatrix FiniteDifferenceFisher(const CalibrationModel& truth, const Design& d) {
  const auto F = [&](const ParamVector& xi, const Eigen::Vector3d& l) {
    return CalibrationModel(xi).Inverse(l).squaredNorm() - d.K * d.K;
  };
  const double h0 = std::cbrt(std::numeric_limits<double>::epsilon());
  const double s2 = d.sigma * d.sigma / d.samples_per_position;
  ParamMatrix J = ParamMatrix::Zero();
  for (const Eigen::Vector3d& u : d.directions) {
    const Eigen::Vector3d l = truth.Forward(d.K * u);
    ParamRow A;
    for (int j = 0; j < kNumParams; ++j) {
      ParamVector plus = truth.xi(), minus = truth.xi();
      const double h = h0 * std::max(1.0, std::abs(plus[j]));
      plus[j] += h;
      minus[j] -= h;
      A[j] = (F(plus, l) - F(minus, l)) / (plus[j] - minus[j]);
    }
    Eigen::RowVector3d B;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d plus = l, minus = l;
      const double h = h0 * std::max(1.0, std::abs(l[k]));
      plus[k] += h;
      minus[k] -= h;
      B[k] = (F(truth.xi(), plus) - F(truth.xi(), minus)) / (plus[k] - minus[k]);
    }
    J += A.transpose() * A / (s2 * B.squaredNorm());
  }
  return J;
}

// F is a polynomial in l and smooth in xi: the differences carry ~h^2 ~ 4e-11
// truncation and eps |F terms| / h ~ 2e-11 rounding, relative to entries ~K^2; the
// eigenvalues of the scaled matrix (condition < 100 here) then agree to ~1e-9: 1e-7.
TEST(DesignScoresTest, NormCriteriaMatchFiniteDifferenceFisher) {
  const std::vector<std::pair<CalibrationModel, Design>> cases = {
      {Table1Accelerometer(), AccelDesign(Cube26Directions())},
      {LargeErrorAccelerometer(), AccelDesign(Cube26Directions())},
      {LargeErrorAccelerometer(), AccelDesign(RandomDirections(30, 11))},
  };
  for (const auto& [truth, design] : cases) {
    const ParamVector c = DefaultParameterScales(design.K);
    const ParamMatrix Js =
        c.asDiagonal() * FiniteDifferenceFisher(truth, design) * c.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<ParamMatrix> eig(Js);
    const Eigen::VectorXd l = eig.eigenvalues();
    const DesignScores s = ScoreDesign(Method::kNorm, truth, design);
    ASSERT_TRUE(s.identifiable());
    ExpectCriteriaNear(*s.criteria, FromEigenvalues({l.data(), l.data() + l.size()}),
                       1e-7, "n = " + std::to_string(design.directions.size()));
  }
}

// --- Every named position set against an independent information -------------------

// MSPM's information from the rows of H = dl/dxi written out from Eq. (4) (as in
// KnownOrientationMatchesClosedForm, unscaled): l is linear in xi, so H holds at any
// truth.
ParamMatrix KnownOrientationFisherByHand(const Design& d) {
  const double s2 = d.sigma * d.sigma / d.samples_per_position;
  ParamMatrix J = ParamMatrix::Zero();
  for (const Eigen::Vector3d& u : d.directions) {
    const Eigen::Vector3d x = d.K * u;
    Eigen::Matrix<double, 3, kNumParams> H = Eigen::Matrix<double, 3, kNumParams>::Zero();
    H(0, kSfX) = x.x();
    H(1, kSfY) = x.y();
    H(2, kSfZ) = x.z();
    H(0, kBiasX) = H(1, kBiasY) = H(2, kBiasZ) = 1.0;
    H(1, kThetaYz) = -x.x();
    H(2, kThetaZy) = x.x();
    H(2, kThetaZx) = -x.y();
    J += H.transpose() * H / s2;
  }
  return J;
}

// sqrt(diag(J^-1)), J inverted through its scaled form (condition < 1e4 here).
ParamVector BoundOf(const ParamMatrix& J, const ParamVector& c) {
  const ParamMatrix Js = c.asDiagonal() * J * c.asDiagonal();
  const ParamMatrix inverse = c.asDiagonal() * Js.inverse() * c.asDiagonal();
  return inverse.diagonal().cwiseSqrt();
}

// Every named set of sim/position_set.h, as the library makes it: MPM's bound against
// the finite-difference information (1e-7 relative on the criteria, so ~1e-6 on a
// bound through the inverse: 1e-5), MSPM's against the hand-written H (rounding:
// 1e-10). A set the norm cannot resolve (six: th; corners8: the SF) has that many
// eigenvalues of the finite-difference information below 1e-6 of the largest.
TEST(DesignScoresTest, EveryNamedSetsBoundMatchesAnIndependentInformation) {
  const CalibrationModel truth = Table1Accelerometer();
  for (const char* spec : {"six", "cube26", "cube18", "cube14", "cube20", "edges12",
                           "corners8", "fibonacci:14", "fibonacci:26", "cap:14:90",
                           "cap:26:45", "random:14", "random:26:3"}) {
    const Design design = AccelDesign(sim::MakePositionSet(spec).directions);
    const ParamVector c = DefaultParameterScales(design.K);
    const DesignScores mspm = ScoreDesign(Method::kKnownOrientationLsq, truth, design);
    ASSERT_TRUE(mspm.identifiable()) << spec;
    const ParamVector by_hand = BoundOf(KnownOrientationFisherByHand(design), c);
    const DesignScores mpm = ScoreDesign(Method::kNorm, truth, design);
    const ParamMatrix fd = FiniteDifferenceFisher(truth, design);
    const Eigen::VectorXd l =
        Eigen::SelfAdjointEigenSolver<ParamMatrix>(c.asDiagonal() * fd * c.asDiagonal())
            .eigenvalues();
    const auto resolved = std::count_if(
        l.data(), l.data() + l.size(), [&](double v) { return v > 1e-6 * l.maxCoeff(); });
    EXPECT_EQ(mpm.rank, resolved) << spec;
    const std::string_view name(spec);
    EXPECT_EQ(mpm.identifiable(), name != "six" && name != "corners8") << spec;
    const ParamVector by_differences =
        mpm.identifiable() ? BoundOf(fd, c) : ParamVector();
    for (int j = 0; j < kNumParams; ++j) {
      EXPECT_NEAR(mspm.crlb_std[j], by_hand[j], 1e-10 * by_hand[j]) << spec << " " << j;
      if (mpm.identifiable()) {
        EXPECT_NEAR(mpm.crlb_std[j], by_differences[j], 1e-5 * by_differences[j])
            << spec << " " << j;
      }
    }
  }
}

// --- Scaling --------------------------------------------------------------------------

// With the default scales the criteria are those of (cK/s)^2 M, M dimensionless: the
// same accelerometer in g (K = 1, sigma 4.7e-3 g, bias in g) and in m/s^2 scores the
// same, up to the rounding of the two routes (1e-12).
TEST(DesignScoresTest, DefaultScalesMakeTheCriteriaUnitFree) {
  const Design si = AccelDesign(Cube26Directions());
  const Design in_g{Cube26Directions(), 1.0, kSigma / kGravity, kSamples};
  ParamVector xi_g = Table1Accelerometer().xi();
  xi_g.segment<3>(kBiasX) /= kGravity;
  for (const Method method : {Method::kKnownOrientationLsq, Method::kNorm}) {
    const DesignScores a = ScoreDesign(method, Table1Accelerometer(), si);
    const DesignScores b = ScoreDesign(method, CalibrationModel(xi_g), in_g);
    ExpectCriteriaNear(*b.criteria, *a.criteria, 1e-12, std::string(MethodName(method)));
  }
}

// Given scales 2c: J_s = 4 C J C, so D and E x4, A / 4, the condition unchanged.
TEST(DesignScoresTest, GivenScalesRescaleTheCriteria) {
  const Design design = AccelDesign(RandomDirections(20, 5));
  const DesignScores base = ScoreDesign(Method::kNorm, Table1Accelerometer(), design);
  DesignScoreOptions twice;
  twice.parameter_scales = 2.0 * DefaultParameterScales(design.K);
  const DesignScores s = ScoreDesign(Method::kNorm, Table1Accelerometer(), design, twice);
  DesignCriteria expected = *base.criteria;
  expected.d *= 4.0;
  expected.log_det += 9.0 * std::log(4.0);
  expected.a /= 4.0;
  expected.e *= 4.0;
  ExpectCriteriaNear(*s.criteria, expected, 1e-12, "2c");
  EXPECT_EQ(s.parameter_scales, *twice.parameter_scales);
}

// --- Rank-deficient designs
// -------------------------------------------------------------

void ExpectNotIdentifiable(const DesignScores& s, int rank,
                           const std::vector<std::string_view>& unobservable) {
  EXPECT_FALSE(s.identifiable());
  EXPECT_FALSE(s.criteria.has_value());
  EXPECT_EQ(s.rank, rank);
  EXPECT_EQ(s.unobservable, unobservable);
  EXPECT_TRUE(s.crlb_std.allFinite());
  EXPECT_TRUE(s.scaled_fisher.allFinite());
}

// The structures of crlb_test.cc: six faces cannot see th by the norm; corners only
// see SF_x + SF_y + SF_z, and at a truth with th != 0 that leaves th unestimable too;
// SPM without the six faces sees nothing; MSPM on the equator cannot see SF_z (its
// regressor K u_z is 0).
TEST(DesignScoresTest, RankDeficientDesignsAreFlaggedWithNames) {
  ExpectNotIdentifiable(
      ScoreDesign(Method::kNorm, Table1Accelerometer(), AccelDesign(FaceDirections())), 6,
      {"theta_yz", "theta_zy", "theta_zx"});
  ExpectNotIdentifiable(
      ScoreDesign(Method::kNorm, Table1Accelerometer(), AccelDesign(CornerDirections())),
      7, {"sf_x", "sf_y", "sf_z", "theta_yz", "theta_zy", "theta_zx"});
  ExpectNotIdentifiable(ScoreDesign(Method::kSixPosition, Table1Accelerometer(),
                                    AccelDesign(CornerDirections())),
                        0, {"sf_x", "sf_y", "sf_z", "b_x", "b_y", "b_z"});
  ExpectNotIdentifiable(ScoreDesign(Method::kKnownOrientationLsq, Table1Accelerometer(),
                                    AccelDesign(EquatorDirections(12))),
                        8, {"sf_z"});
}

// --- Preconditions
// -----------------------------------------------------------------------

TEST(DesignScoresTest, BadInputsThrowNamingTheField) {
  const Design design = AccelDesign(Cube26Directions());
  for (const double bad : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    DesignScoreOptions options;
    options.parameter_scales = DefaultParameterScales(design.K);
    (*options.parameter_scales)[kBiasY] = bad;
    ExpectInvalidArgument(
        [&] { ScoreDesign(Method::kNorm, CalibrationModel(), design, options); },
        "parameter_scales[b_y]");
  }
  ExpectInvalidArgument([] { DefaultParameterScales(0.0); }, "K");
  Design bad = design;
  bad.sigma = -1.0;
  ExpectInvalidArgument([&] { ScoreDesign(Method::kNorm, CalibrationModel(), bad); },
                        "sigma");
}

}  // namespace
}  // namespace mpcal::estimators::testing
