// SPDX-License-Identifier: BSD-3-Clause
// Estimability and the bound at the truth (estimators/bound/crlb.h) against an
// independent calculation: the full information of the explicit model with its nuisances,
// built from Eq. (4) written out here in long double, decomposed in long double.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <bitset>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "estimators/bound/crlb.h"
#include "tests/estimators/test_designs.h"

namespace mpcal::estimators::testing {
namespace {

using Real = long double;
using MatrixL = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using VectorL = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
using Vector3L = Eigen::Matrix<Real, 3, 1>;
using Matrix3L = Eigen::Matrix<Real, 3, 3>;
using Params = std::bitset<kNumParams>;

constexpr double kDeg = std::numbers::pi / 180.0;

Design AccelDesign(std::vector<Eigen::Vector3d> directions) {
  return {std::move(directions), kGravity, 4.7e-3 * kGravity, 4100};
}

Params Bits(std::initializer_list<int> params) {
  Params bits;
  for (const int p : params) bits.set(p);
  return bits;
}

// --- The independent calculation ---------------------------------------------------

// T(xi) of Eq. (4), written out.
Matrix3L TOf(const VectorL& p) {
  Matrix3L T;
  T << 1 + p[kSfX], 0, 0,            //
      -p[kThetaYz], 1 + p[kSfY], 0,  //
      p[kThetaZy], -p[kThetaZx], 1 + p[kSfZ];
  return T;
}

// l = T(xi) K u + b (4).
Vector3L Reading(const VectorL& p, const Vector3L& u, Real K) {
  return TOf(p) * (K * u) + Vector3L(p[kBiasX], p[kBiasY], p[kBiasZ]);
}

// A tangent basis (f1, f2) at u built unlike the library's (only its span matters):
// a fixed helper w without its u-part, w2 where w1 is too close to u.
std::pair<Vector3L, Vector3L> Tangents(const Vector3L& u) {
  const Vector3L w1 = Vector3L(0.3L, -0.5L, 0.8L).normalized();
  const Vector3L w2 = Vector3L(0.8L, 0.3L, 0.0L).normalized();
  const Vector3L w = std::abs(w1.dot(u)) < 0.7L ? w1 : w2;
  const Vector3L f1 = (w - w.dot(u) * u).normalized();
  return {f1, u.cross(f1)};
}

// The Jacobian of all readings with respect to (xi[, a_1, c_1, .., a_n, c_n]), where
// u_i(a, c) = normalize(u_i + a f1 + c f2) when the directions are nuisances. l is
// affine in xi, so a central difference with step 1 is exact up to rounding
// (eps |l|); in (a, c) the step cbrt(eps) leaves a truncation h^2 ~ 2e-13 and a
// rounding eps / h ~ 2e-13, relative (eps of long double, 1.1e-19).
MatrixL Jacobian(const CalibrationModel& truth, const Design& design, bool nuisances) {
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  const Real K = design.K;
  const VectorL xi = truth.xi().cast<Real>();
  MatrixL G = MatrixL::Zero(3 * n, kNumParams + (nuisances ? 2 * n : 0));
  const Real h = std::cbrt(std::numeric_limits<Real>::epsilon());
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vector3L u = design.directions[static_cast<std::size_t>(i)].cast<Real>();
    for (int j = 0; j < kNumParams; ++j) {
      VectorL plus = xi, minus = xi;
      plus[j] += 1;
      minus[j] -= 1;
      G.block<3, 1>(3 * i, j) = (Reading(plus, u, K) - Reading(minus, u, K)) / 2;
    }
    if (!nuisances) continue;
    const auto [f1, f2] = Tangents(u);
    for (int k = 0; k < 2; ++k) {
      const Vector3L f = k == 0 ? f1 : f2;
      const Vector3L up = (u + h * f).normalized(), down = (u - h * f).normalized();
      G.block<3, 1>(3 * i, kNumParams + 2 * i + k) =
          (Reading(xi, up, K) - Reading(xi, down, K)) / (2 * h);
    }
  }
  return G;
}

struct Reference {
  Params estimable;
  ParamVector std = ParamVector::Zero();
  int rank = 0;  // of the information of xi (the nuisance block is regular)
};

// Thresholds of the reference. Its information F is accurate to ~2e-13 relative
// (above), so an exact null direction of the correlation-scaled F has an eigenvalue
// of ~eps (1e-19) of the largest, from the eigen-solve, while the smallest nonzero
// ones of these designs are above 1e-9 (seen: >= 1.6e-8 in the bands, >= 0.06 on the
// planes). 1e-14 splits them; a null eigenvector is then accurate to ~1e-19 / 1e-9,
// so a part <= 1e-7 of e_j in the null space is rounding, while that of a parameter
// that is not estimable is >= th ~ 1e-3 (seen: >= 6e-4).
constexpr Real kReferenceNull = 1e-14L;
constexpr Real kReferenceRange = 1e-7L;
// Agreement of the bounds. The reference's F is within ~2e-13 of the truth; in a band
// of half-width h ~ 5e-4 the information of a parameter the plane cannot see is the
// residual, of size h, of its column after the nuisances, so the error grows to
// ~2e-13 / h ~ 4e-10. The library's C of these designs has a condition <= ~6e4, so
// its (n + 16) eps rounding becomes <= ~1e-9. 1e-8 leaves a margin over both (seen:
// 6e-11 in the bands, 4e-14 on the exact planes).
constexpr double kAgree = 1e-8;

// From the full information F = G^T G / s^2: e_j (j < 9) in the range of F, and
// (F^+)_jj through the correlation-scaled eigen-decomposition; a zero column is not
// estimable and is left out.
Reference ReferenceBound(const CalibrationModel& truth, const Design& design,
                         bool nuisances) {
  const MatrixL G = Jacobian(truth, design, nuisances);
  const Real s2 = Real(design.sigma) * design.sigma / design.samples_per_position;
  const MatrixL F = G.transpose() * G / s2;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index j = 0; j < F.rows(); ++j) {
    if (F(j, j) > 0) kept.push_back(j);
  }
  const auto m = static_cast<Eigen::Index>(kept.size());
  MatrixL C(m, m);
  VectorL d(m);
  for (Eigen::Index a = 0; a < m; ++a) d[a] = 1 / std::sqrt(F(kept[a], kept[a]));
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < m; ++b) C(a, b) = d[a] * F(kept[a], kept[b]) * d[b];
  }
  const Eigen::SelfAdjointEigenSolver<MatrixL> eig(C);
  const VectorL& lambda = eig.eigenvalues();
  const auto null_count = (lambda.array() <= kReferenceNull * lambda[m - 1]).count();
  Reference r;
  r.rank = static_cast<int>(m - null_count - (F.rows() - kNumParams));
  const MatrixL V = eig.eigenvectors().rightCols(m - null_count);
  const VectorL inverse = lambda.tail(m - null_count).cwiseInverse();
  for (Eigen::Index a = 0; a < m && kept[a] < kNumParams; ++a) {
    const auto j = static_cast<int>(kept[a]);
    if (eig.eigenvectors().row(a).head(null_count).norm() > kReferenceRange) continue;
    r.estimable.set(j);
    const Real variance = d[a] * d[a] * (V.row(a).cwiseAbs2() * inverse)(0);
    r.std[j] = static_cast<double>(std::sqrt(variance));
  }
  return r;
}

// ComputeCrlb against the reference: the same estimable set and rank, and every bound
// within `relative` of the reference's.
void ExpectMatchesReference(Method method, const CalibrationModel& truth,
                            const Design& design, double relative,
                            const std::string& what) {
  const Crlb crlb = ComputeCrlb(method, truth, design);
  const Reference ref = ReferenceBound(truth, design, method == Method::kNorm);
  EXPECT_EQ(crlb.observable, ref.estimable) << what;
  EXPECT_EQ(crlb.rank, ref.rank) << what;
  for (int j = 0; j < kNumParams; ++j) {
    if (!ref.estimable[j]) continue;
    EXPECT_NEAR(crlb.std[j], ref.std[j], relative * ref.std[j])
        << what << " " << ParamName(j);
  }
}

// --- Designs -------------------------------------------------------------------------

// The fibonacci lattice: z_i = 1 - (2i + 1) / n, golden-angle azimuths.
std::vector<Eigen::Vector3d> Fibonacci(int count) {
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double rho = std::sqrt(1.0 - z * z);
    directions.emplace_back(rho * std::cos(golden_angle * i),
                            rho * std::sin(golden_angle * i), z);
  }
  return directions;
}

// The directions of `points` (none on the axis `thin`: 0 x, 1 y, 2 z) with their
// thin coordinate t scaled to factor t and the other two rescaled to keep the
// direction unit and its azimuth about that axis: a band |u_thin| <= factor.
std::vector<Eigen::Vector3d> Squash(std::vector<Eigen::Vector3d> points, int thin,
                                    double factor) {
  for (Eigen::Vector3d& u : points) {
    const double t = factor * u[thin];
    const double rho_ratio = std::sqrt((1.0 - t * t) / (1.0 - u[thin] * u[thin]));
    u *= rho_ratio;
    u[thin] = t;
  }
  return points;
}

// 12 directions on the great circle of the coordinate plane orthogonal to axis
// `thin`, offset from the axes; the thin coordinate exactly 0.
std::vector<Eigen::Vector3d> Plane(int thin) {
  std::vector<Eigen::Vector3d> directions;
  for (int k = 0; k < 12; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / 12 + 0.1;
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    u[(thin + 1) % 3] = std::cos(phi);
    u[(thin + 2) % 3] = std::sin(phi);
    directions.push_back(u);
  }
  return directions;
}

// --- Exact planes ---------------------------------------------------------------------

// The null space at the truth. A perturbation (dT, db) is unseen by the norm methods
// when n_i^T (K dT u_i + db) = 0 at every position, n_i ~ T^-T u_i; with W = T^-1 dT
// (lower triangular, as dT is) and c = T^-1 db that reads K u_i^T W u_i + c^T u_i = 0:
// the condition at the ideal sensor, for (W, c). So the null space at the truth is
// {(T W, T c)} for (W, c) in the one at T = I: of the same dimension (rank), but it
// touches more parameters. In the xz-plane (u_y = 0) the ideal one is spanned by W =
// E_yy, E_yx, E_zy (SF_y, th_yz, th_zx) and c = e_y (b_y); at the truth T E_yx has a
// (z, x) entry -th_zx (th_zy) and T e_y a z-component -th_zx (b_z): only SF_x, SF_z,
// b_x remain estimable, where T = I would also give b_z and th_zy. In the yz-plane
// (E_xx, E_yx, E_zx, e_x) T e_x = (1 + SF_x, -th_yz, th_zy) takes b_y and b_z: SF_y,
// SF_z, th_zx remain. In the xy-plane (E_zz, E_zx, E_zy, e_z) T keeps every one in
// row z: the estimable set is that of T = I. With known directions the information
// does not depend on the truth (l is affine in xi): the columns of the parameters
// that multiply the missing coordinate are 0.
TEST(CrlbEstimabilityTest, ExactPlanesMatchTheReferenceAtTheTruth) {
  const Params norm_estimable[3] = {Bits({kSfY, kSfZ, kThetaZx}),
                                    Bits({kSfX, kSfZ, kBiasX}),
                                    Bits({kSfX, kSfY, kBiasX, kBiasY, kThetaYz})};
  const Params known_unseen[3] = {Bits({kSfX, kThetaYz, kThetaZy}),
                                  Bits({kSfY, kThetaZx}), Bits({kSfZ})};
  for (int thin = 0; thin < 3; ++thin) {
    const Design design = AccelDesign(Plane(thin));
    for (const CalibrationModel& truth :
         {LargeErrorAccelerometer(), Table1Accelerometer()}) {
      const std::string what = "plane without axis " + std::to_string(thin);
      const Crlb norm = ComputeCrlb(Method::kNorm, truth, design);
      EXPECT_EQ(norm.observable, norm_estimable[thin]) << what;
      EXPECT_EQ(norm.rank, 5) << what;
      const Crlb known = ComputeCrlb(Method::kKnownOrientationLsq, truth, design);
      EXPECT_EQ(known.observable, ~known_unseen[thin]) << what;
      for (const Method method : {Method::kNorm, Method::kKnownOrientationLsq}) {
        ExpectMatchesReference(method, truth, design, kAgree, what);
      }
    }
  }
  // At the ideal sensor the xz-plane also gives b_z and th_zy (the rule of T = I).
  EXPECT_EQ(
      ComputeCrlb(Method::kNorm, CalibrationModel(), AccelDesign(Plane(1))).observable,
      Bits({kSfX, kSfZ, kBiasX, kBiasZ, kThetaZy}));
}

// --- Thin bands ---------------------------------------------------------------------

// 64 fibonacci directions squashed into a band |u_thin| <= h = sin(0.03 deg) ~ 5e-4
// about each coordinate plane: the information of the parameters the plane cannot see
// is small (about the xy-plane SF_z's is ~h^4 / 5 ~ 1.5e-14 per position against ~1
// of the others) but not 0, so all nine are estimable, with large bounds, and none
// may be computed as if another were known.
TEST(CrlbEstimabilityTest, ThinBandsAreFullRankWithTheReferenceBounds) {
  for (int thin = 0; thin < 3; ++thin) {
    const Design design = AccelDesign(Squash(Fibonacci(64), thin, std::sin(0.03 * kDeg)));
    for (const CalibrationModel& truth :
         {LargeErrorAccelerometer(), Table1Accelerometer()}) {
      for (const Method method : {Method::kNorm, Method::kKnownOrientationLsq}) {
        const std::string what =
            std::string(MethodName(method)) + " band about axis " + std::to_string(thin);
        const Crlb crlb = ComputeCrlb(method, truth, design);
        EXPECT_EQ(crlb.rank, 9) << what;
        EXPECT_TRUE(crlb.observable.all()) << what;
        ExpectMatchesReference(method, truth, design, kAgree, what);
      }
    }
  }
}

// --- Rounding -------------------------------------------------------------------------

// Faces that are axes only up to rounding, as cos(pi / 2) = 6.1e-17 leaves them. The
// columns they give the angles (e.g. th_zy: u_x n_z ~ 6e-17 at +z, an information
// ~4e-33 of the trace, under the noise level (2 16 eps)^2 ~ 5e-28 of rule (1) in
// crlb.cc) are rounding noise, so the norm sees what it sees from the exact faces: th
// unobservable, the same bounds on SF and b (to the rounding of the eigen-solve,
// 1e-12). Kept, the th_zy column would make SF_z and b_z confounded with th_zy.
TEST(CrlbEstimabilityTest, FacesOffByRoundingSeeWhatTheExactFacesSee) {
  const double c = std::cos(std::numbers::pi / 2);
  ASSERT_GT(c, 0.0);
  std::vector<Eigen::Vector3d> rounded = FaceDirections();
  rounded[2] = Eigen::Vector3d(c, 1.0, 0.0);  // +y
  rounded[4] = Eigen::Vector3d(c, c, 1.0);    // +z
  for (const CalibrationModel& truth :
       {Table1Accelerometer(), LargeErrorAccelerometer()}) {
    const Crlb exact = ComputeCrlb(Method::kNorm, truth, AccelDesign(FaceDirections()));
    const Crlb near = ComputeCrlb(Method::kNorm, truth, AccelDesign(rounded));
    EXPECT_EQ(exact.observable, Bits({kSfX, kSfY, kSfZ, kBiasX, kBiasY, kBiasZ}));
    EXPECT_EQ(near.observable, exact.observable);
    EXPECT_EQ(near.rank, 6);
    for (int j = kSfX; j <= kBiasZ; ++j) {
      EXPECT_NEAR(near.std[j], exact.std[j], 1e-12 * exact.std[j]) << ParamName(j);
    }
  }
}

// --- Size ---------------------------------------------------------------------------

// A million positions: O(n) time, O(1) memory (the dense (9 + 2n)^2 route would need
// 32 TB). At the ideal sensor the information per position of the fibonacci lattice
// tends to the sphere's moments E u_k^2 = 1/3, E u_k^4 = 1/5, E u_k^2 u_l^2 = 1/15
// (k != l), odd ones 0. Norm (n = u, design_scores_test.cc): per position
// SF: K^2 ((2/15) I + (1/15) 1 1^T), b: I / 3, th: K^2 I / 15, uncoupled, so
//   std(SF) = sqrt(6) r / K,  std(b) = sqrt(3) r,  std(th) = sqrt(15) r / K,
// r = s / sqrt(n). Known directions (the rows of H in crlb_test.cc): SF: K^2 / 3,
// b: 1, th: K^2 / 3, uncoupled: std(SF) = std(th) = sqrt(3) r / K, std(b) = r. The
// lattice's z_i are the midpoints of n equal slices of [-1, 1], and each moment is
// O(1 / n) of the sphere's: by Abel summation, as the golden-angle partial sums of
// cos(k phi_i), sin(k phi_i) for the harmonics k <= 4 of a degree-4 moment are
// bounded by 1 / |sin(k theta / 2)| <= 2.3, and the weights (powers of rho_i, z_i)
// vary by at most 2 over the lattice, each moment is within ~7 / n of the sphere's,
// ~1e-4 of the smallest (1/15) for n = 1e6; the midpoint z_i add O(1 / n^2). 1e-3
// (seen: 1e-11; the lattice does better than this bound).
TEST(CrlbEstimabilityTest, AMillionDirectionsTakeLinearTimeAndConstantMemory) {
  constexpr int kCount = 1000000;
  const Design design = AccelDesign(Fibonacci(kCount));
  const double r = design.sigma / std::sqrt(design.samples_per_position * 1.0 * kCount);
  const double K = design.K;
  const ParamVector norm_expected =
      (ParamVector() << Eigen::Vector3d::Constant(std::sqrt(6.0) * r / K),
       Eigen::Vector3d::Constant(std::sqrt(3.0) * r),
       Eigen::Vector3d::Constant(std::sqrt(15.0) * r / K))
          .finished();
  const ParamVector known_expected =
      (ParamVector() << Eigen::Vector3d::Constant(std::sqrt(3.0) * r / K),
       Eigen::Vector3d::Constant(r), Eigen::Vector3d::Constant(std::sqrt(3.0) * r / K))
          .finished();
  const Crlb norm = ComputeCrlb(Method::kNorm, CalibrationModel(), design);
  const Crlb known =
      ComputeCrlb(Method::kKnownOrientationLsq, CalibrationModel(), design);
  for (int j = 0; j < kNumParams; ++j) {
    EXPECT_NEAR(norm.std[j], norm_expected[j], 1e-3 * norm_expected[j]) << ParamName(j);
    EXPECT_NEAR(known.std[j], known_expected[j], 1e-3 * known_expected[j])
        << ParamName(j);
  }
  for (const Method method :
       {Method::kNorm, Method::kKnownOrientationLsq, Method::kSixPosition}) {
    const Crlb at_truth = ComputeCrlb(method, LargeErrorAccelerometer(), design);
    EXPECT_EQ(at_truth.rank, method == Method::kSixPosition ? 0 : 9);  // no faces
    EXPECT_EQ(at_truth.observable.count(), method == Method::kSixPosition ? 0u : 9u);
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
