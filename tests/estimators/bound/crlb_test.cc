// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/bound/crlb.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <bitset>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "tests/estimators/test_designs.h"
#include "tests/estimators/test_util.h"

namespace mpcal::estimators::testing {
namespace {

constexpr double kMilliG = kGravity * 1e-3;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kSamples = 4100;  // [Paper]: sample size per position

Design AccelDesign(std::vector<Eigen::Vector3d> directions) {
  return {std::move(directions), kGravity, 4.7 * kMilliG, kSamples};
}

// Gyro on a turntable: K = 30 deg/s, sigma = 0.60 deg/s, in rad/s.
Design GyroDesign(std::vector<Eigen::Vector3d> directions) {
  return {std::move(directions), 30.0 * kDeg, 0.60 * kDeg, kSamples};
}
// Table 1 gyro true values: SF 3e-4, b 0.05 deg/s, th 0.02 deg.
CalibrationModel GyroTable1() {
  return CalibrationModel::FromParts(Eigen::Vector3d::Constant(3e-4),
                                     Eigen::Vector3d::Constant(0.05 * kDeg),
                                     Eigen::Vector3d::Constant(0.02 * kDeg));
}

// `count` equally spaced directions on the great circle orthogonal to `normal`.
std::vector<Eigen::Vector3d> GreatCircle(const Eigen::Vector3d& normal, int count) {
  const Eigen::Vector3d m = normal.normalized();
  const Eigen::Vector3d p = m.unitOrthogonal();
  const Eigen::Vector3d q = m.cross(p);
  std::vector<Eigen::Vector3d> directions;
  for (int k = 0; k < count; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / count;
    directions.push_back(std::cos(phi) * p + std::sin(phi) * q);
  }
  return directions;
}

// |D (A - B) D|_F / |D B D|_F with D = diag(B)^-1/2: a relative difference that does
// not let the large (SF, th: K^2/s^2) entries hide the small (b: 1/s^2) ones.
double ScaledDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::VectorXd d = b.diagonal().cwiseSqrt().cwiseInverse();
  return (d.asDiagonal() * (a - b) * d.asDiagonal()).norm() /
         (d.asDiagonal() * b * d.asDiagonal()).norm();
}

std::bitset<kNumParams> Bits(std::initializer_list<int> params) {
  std::bitset<kNumParams> bits;
  for (const int p : params) bits.set(p);
  return bits;
}

std::bitset<kNumParams> Unobservable(const Crlb& crlb) {
  return crlb.estimated & ~crlb.observable;
}

// Checks common to every bound: finite, zero exactly where not observable, positive
// where observable.
void ExpectConsistent(const Crlb& crlb) {
  EXPECT_TRUE(crlb.std.allFinite());
  EXPECT_TRUE(crlb.covariance.allFinite());
  for (int j = 0; j < kNumParams; ++j) {
    if (crlb.observable[j]) {
      EXPECT_GT(crlb.std[j], 0.0) << ParamName(j);
    } else {
      EXPECT_EQ(crlb.std[j], 0.0) << ParamName(j);
      EXPECT_TRUE(crlb.covariance.row(j).isZero(0.0)) << ParamName(j);
    }
  }
}

// --- The two norm-method routes -------------------------------------------------

// Both are sums of n rank-1 terms H^T n n^T H / (s^2 |n|^2); the explicit route gets
// each as J_xx - J_xn J_nn^-1 J_nx, a cancellation of terms about 3 times the result,
// solved with well-conditioned 2x2 blocks (cond ~ ((1+SF)/(1-SF))^2). Both are then
// accurate to a few hundred eps at most (~1e-15 seen); 1e-12 leaves the margin.
constexpr double kRoutesAgree = 1e-12;

TEST(CrlbTest, ExplicitAndGaussHelmertNormalMatricesAgree) {
  struct Case {
    const char* name;
    CalibrationModel truth;
    Design design;
  };
  std::vector<Eigen::Vector3d> random = RandomDirections(40, 20240601);
  // Near +-z and exactly +-z exercise the tangent basis where azimuth fails.
  random.push_back(Eigen::Vector3d(1e-12, -2e-12, 1.0).normalized());
  random.push_back(-Eigen::Vector3d::UnitZ());
  const std::vector<Case> cases = {
      {"cube26 table1 accel", Table1Accelerometer(), AccelDesign(Cube26Directions())},
      {"cube26 large error", LargeErrorAccelerometer(), AccelDesign(Cube26Directions())},
      {"cube26 gyro", GyroTable1(), GyroDesign(Cube26Directions())},
      {"random large error", LargeErrorAccelerometer(), AccelDesign(random)},
      {"random gyro", GyroTable1(), GyroDesign(random)},
  };
  for (const Case& c : cases) {
    const ParamMatrix explicit_norm = FisherExplicitNorm(c.truth, c.design);
    const ParamMatrix gauss_helmert = FisherGaussHelmertNorm(c.truth, c.design);
    EXPECT_LT(ScaledDifference(explicit_norm, gauss_helmert), kRoutesAgree) << c.name;
    EXPECT_LT((explicit_norm - gauss_helmert).norm() / gauss_helmert.norm(), kRoutesAgree)
        << c.name;
  }
}

// --- Known orientation against hand computation ---------------------------------

// Pair +-x, x = +-K e_x. By Eq. (4) the rows of H are
//   l_x: SF_x -> +-K, b_x -> 1;  l_y: b_y -> 1, th_yz -> -x_x = -+K;
//   l_z: b_z -> 1, th_zy -> x_x = +-K;  SF_y, SF_z, th_zx -> 0 (they multiply x_y, x_z).
// Summed over the pair, each squared entry gives 2 (b) or 2 K^2 (SF_x, th_yz, th_zy)
// over s^2, and every cross term is K - K = 0: J is diagonal, so
//   var(b_x) = s^2 / 2,  var(SF_x) = s^2 / (2 K^2)   (the same for b_y, th_yz, b_z,
//   th_zy).
TEST(CrlbTest, KnownOrientationOfAnAxisPairMatchesHandComputation) {
  const Design design =
      AccelDesign({Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()});
  const double s2 = design.sigma * design.sigma / design.samples_per_position;
  const double K = design.K;
  ParamVector expected_diagonal = ParamVector::Zero();
  expected_diagonal[kSfX] = expected_diagonal[kThetaYz] = expected_diagonal[kThetaZy] =
      2.0 * K * K / s2;
  expected_diagonal[kBiasX] = expected_diagonal[kBiasY] = expected_diagonal[kBiasZ] =
      2.0 / s2;

  const ParamMatrix J = FisherKnownOrientation(LargeErrorAccelerometer(), design);
  // Each entry is a sum of two products: exact to a few eps of 2 K^2 / s^2.
  const double tolerance = 1e-14 * 2.0 * K * K / s2;
  EXPECT_LT((J - ParamMatrix(expected_diagonal.asDiagonal())).cwiseAbs().maxCoeff(),
            tolerance);

  const Crlb crlb =
      ComputeCrlb(Method::kKnownOrientationLsq, LargeErrorAccelerometer(), design);
  EXPECT_EQ(crlb.rank, 6);
  EXPECT_EQ(Unobservable(crlb), Bits({kSfY, kSfZ, kThetaZx}));
  // The bound is 1 / J_jj through an eigen-decomposition: a few eps relative.
  const double s = std::sqrt(s2);
  EXPECT_NEAR(crlb.std[kBiasX], s / std::sqrt(2.0), 1e-13 * s);
  EXPECT_NEAR(crlb.std[kSfX], s / (std::sqrt(2.0) * K), 1e-13 * s / K);
  EXPECT_NEAR(crlb.std[kThetaYz], s / (std::sqrt(2.0) * K), 1e-13 * s / K);
  ExpectConsistent(crlb);
}

// SPM, th known: axis k's reading l_k over the six faces has regressors SF_k -> K d_k
// (+-K on the +-e_k faces, 0 on the other four) and b_k -> 1 (all six). So the (SF_k,
// b_k) information is diag(2 K^2, 6) / s^2: std(SF_k) = s / (sqrt(2) K), std(b_k) =
// s / sqrt(6). (SPM's closed form b_k = (l+ + l-)/2 reaches only s / sqrt(2): it
// ignores l_k on the four other faces; its SF_k attains the bound.)
TEST(CrlbTest, SixPositionBoundMatchesHandComputation) {
  const Design design = AccelDesign(Cube26Directions());
  const Crlb crlb = ComputeCrlb(Method::kSixPosition, Table1Accelerometer(), design);
  const double s = design.sigma / std::sqrt(design.samples_per_position);
  EXPECT_EQ(crlb.estimated, Bits({kSfX, kSfY, kSfZ, kBiasX, kBiasY, kBiasZ}));
  EXPECT_EQ(crlb.observable, crlb.estimated);
  EXPECT_EQ(crlb.rank, 6);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(crlb.std[kSfX + axis], s / (std::sqrt(2.0) * design.K),
                1e-13 * s / design.K);
    EXPECT_NEAR(crlb.std[kBiasX + axis], s / std::sqrt(6.0), 1e-13 * s);
    EXPECT_EQ(crlb.std[kThetaYz + axis], 0.0);  // not estimated
  }
  EXPECT_TRUE(crlb.fisher.bottomRows<3>().isZero(0.0));
  ExpectConsistent(crlb);
}

// Every face twice (a turntable turning both ways): SPM uses both, the information
// doubles and every std falls by sqrt(2), to the rounding of the eigen-solve (1e-13).
TEST(CrlbTest, SixPositionUsesEveryVisitOfAFace) {
  std::vector<Eigen::Vector3d> twice = Cube26Directions();
  for (int k = 0; k < 6; ++k) twice.push_back(Cube26Directions()[k]);  // the faces
  const Crlb once = ComputeCrlb(Method::kSixPosition, Table1Accelerometer(),
                                AccelDesign(Cube26Directions()));
  const Crlb doubled =
      ComputeCrlb(Method::kSixPosition, Table1Accelerometer(), AccelDesign(twice));
  for (int j = kSfX; j <= kBiasZ; ++j) {
    EXPECT_NEAR(doubled.std[j] * std::sqrt(2.0), once.std[j], 1e-13 * once.std[j])
        << ParamName(j);
  }
}

// --- Scaling --------------------------------------------------------------------

// J is proportional to N / sigma^2 and the correlation-scaled matrix is unchanged, so
// std is proportional to sigma / sqrt(N); the two runs differ only by rounding of the
// eigen-decomposition, ~cond * eps with the correlation-scaled condition < 20 here:
// 1e-12.
TEST(CrlbTest, BoundScalesWithSigmaOverSqrtN) {
  for (const Method method :
       {Method::kSixPosition, Method::kKnownOrientationLsq, Method::kNorm}) {
    const Design base = AccelDesign(Cube26Directions());
    Design scaled = base;
    scaled.sigma = 3.0 * base.sigma;
    scaled.samples_per_position = 100;
    const double expected_ratio = 3.0 * std::sqrt(static_cast<double>(kSamples) / 100.0);
    const Crlb a = ComputeCrlb(method, LargeErrorAccelerometer(), base);
    const Crlb b = ComputeCrlb(method, LargeErrorAccelerometer(), scaled);
    EXPECT_EQ(a.observable, b.observable);
    for (int j = 0; j < kNumParams; ++j) {
      if (!a.observable[j]) continue;
      EXPECT_NEAR(b.std[j] / a.std[j], expected_ratio, 1e-12 * expected_ratio)
          << ParamName(j);
    }
  }
}

// --- Rank and observability -------------------------------------------------------

TEST(CrlbTest, Cube26IsFullRankForEveryMethodThatEstimatesAll) {
  for (const Method method : {Method::kKnownOrientationLsq, Method::kNorm}) {
    const Crlb crlb =
        ComputeCrlb(method, Table1Accelerometer(), AccelDesign(Cube26Directions()));
    EXPECT_EQ(crlb.rank, 9);
    EXPECT_TRUE(crlb.observable.all());
    ExpectConsistent(crlb);
  }
}

// Norm method, u = +-e_k. At the ideal sensor n = u, so only reading l_k counts, and
// by Eq. (4) l_k at x = +-K e_k sees only SF_k and b_k (th multiplies x_x or x_y in
// the rows below the one that is read). At the truth n = T^-T e_k has only components
// k' <= k (T^T is upper triangular), and th_yz, th_zy, th_zx take x_x n_y, x_x n_z,
// x_y n_z, all 0 at every face. Rank 6, all th unobservable.
TEST(CrlbTest, SixFacesCannotSeeNonOrthogonalityByTheNorm) {
  const Crlb crlb =
      ComputeCrlb(Method::kNorm, Table1Accelerometer(), AccelDesign(FaceDirections()));
  EXPECT_EQ(crlb.rank, 6);
  EXPECT_EQ(Unobservable(crlb), Bits({kThetaYz, kThetaZy, kThetaZx}));
  ExpectConsistent(crlb);
}

// Norm method, corners u = s/sqrt(3), s in {+-1}^3. At the ideal sensor u^T H has
// SF_k -> K u_k^2 = K/3 for every k and corner, so only SF_x + SF_y + SF_z is seen;
// b_k -> u_k and th -> -K u_x u_y, K u_x u_z, -K u_y u_z are independent over the
// corners: rank 7, null space W = diag(w) with w_x + w_y + w_z = 0, the three SF
// unobservable. At the truth the null space is T W (crlb_estimability_test.cc):
// scaling the columns of T by w scales th_yz, th_zy (column x) and th_zx (column y)
// with them, so with th != 0 the angles are not estimable either (a bound on them
// would hold the ratios of the SF known). The rank stays 7.
TEST(CrlbTest, CornersCannotSeparateTheScaleFactorsByTheNorm) {
  const Design design = AccelDesign(CornerDirections());
  const Crlb ideal = ComputeCrlb(Method::kNorm, CalibrationModel(), design);
  EXPECT_EQ(ideal.rank, 7);
  EXPECT_EQ(Unobservable(ideal), Bits({kSfX, kSfY, kSfZ}));
  ExpectConsistent(ideal);
  const Crlb crlb = ComputeCrlb(Method::kNorm, Table1Accelerometer(), design);
  EXPECT_EQ(crlb.rank, 7);
  EXPECT_EQ(Unobservable(crlb), Bits({kSfX, kSfY, kSfZ, kThetaYz, kThetaZy, kThetaZx}));
  ExpectConsistent(crlb);
}

// MSPM with the six faces, x = K d: per reading the regressors over the faces are
//   l_x: [K d_x, 1]   l_y: [K d_y, 1, -K d_x]   l_z: [K d_z, 1, K d_x, -K d_y]
// (for SF_k, b_k, then th_yz; th_zy, th_zx), each set independent over the faces:
// rank 2 + 3 + 4 = 9.
TEST(CrlbTest, KnownOrientationFromSixFacesIsFullRank) {
  const Crlb crlb = ComputeCrlb(Method::kKnownOrientationLsq, Table1Accelerometer(),
                                AccelDesign(FaceDirections()));
  EXPECT_EQ(crlb.rank, 9);
  EXPECT_TRUE(crlb.observable.all());
  ExpectConsistent(crlb);
}

TEST(CrlbTest, SixPositionWithoutTheFacesSeesNothing) {
  for (const auto& directions :
       {CornerDirections(), GreatCircle(Eigen::Vector3d::UnitZ(), 12)}) {
    const Crlb crlb =
        ComputeCrlb(Method::kSixPosition, Table1Accelerometer(), AccelDesign(directions));
    EXPECT_EQ(crlb.rank, 0);
    EXPECT_TRUE(crlb.observable.none());
    EXPECT_EQ(crlb.estimated.count(), 6u);
    ExpectConsistent(crlb);
  }
}

// 12 directions on the equator (u_z = 0).
// MSPM: the regressor of SF_z is K u_z = 0; the rest of the rows above stay
// independent: rank 8, SF_z unobservable.
// Norm: u_z = 0 gives n_z = 0 for n = T^-T u at any truth (T^T is upper triangular),
// so n^T H never reads l_z: SF_z, b_z, th_zy, th_zx are unseen (at the ideal sensor,
// n = u: K cos^2, K sin^2, -K cos sin, cos, sin are independent over 12 angles):
// rank 5.
TEST(CrlbTest, EquatorialDirectionsFlagTheUnseenParameters) {
  const Design design = AccelDesign(GreatCircle(Eigen::Vector3d::UnitZ(), 12));
  const Crlb known =
      ComputeCrlb(Method::kKnownOrientationLsq, Table1Accelerometer(), design);
  EXPECT_EQ(known.rank, 8);
  EXPECT_EQ(Unobservable(known), Bits({kSfZ}));
  ExpectConsistent(known);
  const Crlb norm = ComputeCrlb(Method::kNorm, Table1Accelerometer(), design);
  EXPECT_EQ(norm.rank, 5);
  EXPECT_EQ(Unobservable(norm), Bits({kSfZ, kBiasZ, kThetaZy, kThetaZx}));
  ExpectConsistent(norm);
}

// A tilted great circle (normal m with no zero component): no information column is
// zero, so only the eigen-decomposition can find the null space.
// MSPM: on the plane u_z = -(m_x u_x + m_y u_y) / m_z, so in reading l_z the SF_z
// regressor K u_z is a combination of those of th_zy and th_zx: rank 8, those three
// unobservable.
// Norm: the ideal-sensor condition sees f(u) = K u^T S u + b^T u on the circle, with S
// symmetric (SF on the diagonal, th/2 off it): 3 quadratic + 2 linear harmonics, rank
// 5; the null space S = m w^T + w m^T, b ∝ m touches every parameter, and so does T
// times it, the null space at the truth (crlb_estimability_test.cc): all unobservable.
TEST(CrlbTest, TiltedPlaneIsFoundByTheEigenDecomposition) {
  const Design design = AccelDesign(GreatCircle(Eigen::Vector3d(1.0, 2.0, 3.0), 12));
  const Crlb known =
      ComputeCrlb(Method::kKnownOrientationLsq, Table1Accelerometer(), design);
  EXPECT_EQ(known.rank, 8);
  EXPECT_EQ(Unobservable(known), Bits({kSfZ, kThetaZy, kThetaZx}));
  ExpectConsistent(known);
  const Crlb norm = ComputeCrlb(Method::kNorm, Table1Accelerometer(), design);
  EXPECT_EQ(norm.rank, 5);
  EXPECT_TRUE(norm.observable.none());
  ExpectConsistent(norm);
}

// --- Independent check of the norm-method bound -------------------------------------

// Readings l_i(xi, a_i, c_i) = T(xi) K normalize(u_i + a_i f1 + c_i f2) + b, with a
// tangent basis (f1, f2) built differently from the library's (only its span matters).
Eigen::VectorXd ReadingsAt(const Eigen::VectorXd& p, const Design& design,
                           const std::vector<Eigen::Matrix<double, 3, 2>>& bases) {
  const CalibrationModel model(p.head<kNumParams>());
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  Eigen::VectorXd l(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Eigen::Vector3d u =
        (design.directions[k] + bases[k] * p.segment<2>(kNumParams + 2 * i)).normalized();
    l.segment<3>(3 * i) = model.Forward(design.K * u);
  }
  return l;
}

// The full information G^T G / s^2 of (xi, a, c) with G by central differences
// (h = cbrt(eps) max(1, |p_j|)).
Eigen::MatrixXd FiniteDifferenceInformation(const CalibrationModel& truth,
                                            const Design& design) {
  // f1: a fixed helper w with its u-part removed. As (w1.u)^2 + (w2.u)^2 <= 1, the
  // helper used has |w.u| < 0.72, so f1 is well conditioned.
  const Eigen::Vector3d w1 = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Eigen::Vector3d w2 = w1.unitOrthogonal();
  std::vector<Eigen::Matrix<double, 3, 2>> bases;
  for (const Eigen::Vector3d& u : design.directions) {
    const Eigen::Vector3d w = std::abs(w1.dot(u)) < 0.7 ? w1 : w2;
    const Eigen::Vector3d f1 = (w - w.dot(u) * u).normalized();
    Eigen::Matrix<double, 3, 2> basis;
    basis << f1, u.cross(f1);
    bases.push_back(basis);
  }
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  Eigen::VectorXd p = Eigen::VectorXd::Zero(kNumParams + 2 * n);
  p.head<kNumParams>() = truth.xi();
  Eigen::MatrixXd G(3 * n, p.size());
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    const double h =
        std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(p[j]));
    Eigen::VectorXd plus = p, minus = p;
    plus[j] += h;
    minus[j] -= h;
    G.col(j) = (ReadingsAt(plus, design, bases) - ReadingsAt(minus, design, bases)) /
               (plus[j] - minus[j]);
  }
  const double s2 = design.sigma * design.sigma / design.samples_per_position;
  return G.transpose() * G / s2;
}

// l is linear in xi, so its central differences are exact up to rounding,
// eps |l| / h ~ 1e-10 relative; in (a, c) the truncation is ~h^2 ~ 4e-11. Inverting
// the full information amplifies that by its correlation-scaled condition (< 60 for
// these designs): ~6e-9, so 1e-8.
TEST(CrlbTest, NormBoundEqualsInverseOfFiniteDifferenceInformation) {
  const std::vector<std::pair<CalibrationModel, Design>> cases = {
      {LargeErrorAccelerometer(), AccelDesign(Cube26Directions())},
      {GyroTable1(), GyroDesign(RandomDirections(30, 7))},
  };
  for (const auto& [truth, design] : cases) {
    const Eigen::MatrixXd info = FiniteDifferenceInformation(truth, design);
    const Eigen::MatrixXd full_inverse =
        info.ldlt().solve(Eigen::MatrixXd::Identity(info.rows(), info.cols()));
    const Crlb crlb = ComputeCrlb(Method::kNorm, truth, design);
    ASSERT_EQ(crlb.rank, 9);
    EXPECT_LT(ScaledDifference(crlb.covariance,
                               full_inverse.topLeftCorner<kNumParams, kNumParams>()),
              1e-8);
  }
}

// --- Preconditions ----------------------------------------------------------------

void ExpectInvalid(const Design& design, const CalibrationModel& truth,
                   const std::string& field) {
  const std::vector<std::function<void()>> calls = {
      [&] { FisherKnownOrientation(truth, design); },
      [&] { FisherExplicitNorm(truth, design); },
      [&] { FisherGaussHelmertNorm(truth, design); },
      [&] { ComputeCrlb(Method::kNorm, truth, design); },
      [&] { ComputeCrlb(Method::kSixPosition, truth, design); },
  };
  for (const auto& call : calls) ExpectInvalidArgument(call, field);
}

TEST(CrlbTest, BadDesignsThrowNamingTheField) {
  const CalibrationModel truth = Table1Accelerometer();
  const Design good = AccelDesign(Cube26Directions());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  Design d = good;
  d.directions.clear();
  ExpectInvalid(d, truth, "directions");
  for (const Eigen::Vector3d& bad :
       {Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d(nan, 0.0, 1.0),
        Eigen::Vector3d(0.0, inf, 0.0)}) {
    d = good;
    d.directions[3] = bad;
    ExpectInvalid(d, truth, "directions[3]");
  }
  for (const double K : {0.0, -1.0, nan, inf}) {
    d = good;
    d.K = K;
    ExpectInvalid(d, truth, "Design.K");
  }
  for (const double sigma : {0.0, -1e-3, nan, inf}) {
    d = good;
    d.sigma = sigma;
    ExpectInvalid(d, truth, "sigma");
  }
  d = good;
  d.samples_per_position = 0;
  ExpectInvalid(d, truth, "samples_per_position");
}

}  // namespace
}  // namespace mpcal::estimators::testing
