// SPDX-License-Identifier: BSD-3-Clause
// The 9 x 9 normal-equation solver and its unit-free rank test (normal_equations.h).
#include "estimators/internal/normal_equations.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace mpcal::estimators::testing {
namespace {

constexpr int kN = kNumParams;
constexpr double kUnitRoundoff = 0x1p-53;  // u, the unit roundoff of a double
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// gamma_m = m u / (1 - m u), the bound of m accumulated roundings [Higham2002].
double Gamma(int m) { return m * kUnitRoundoff / (1.0 - m * kUnitRoundoff); }

// Uniform in [-1, 1) from a fixed-seed mt19937_64 (its output is specified by the
// standard; the std distributions are not), as in test_designs.cc.
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    return -1.0 + 2.0 * static_cast<double>(engine_() >> 11) * 0x1p-53;
  }
  ParamVector Vector() {
    ParamVector v;
    for (int i = 0; i < kN; ++i) v[i] = (*this)();
    return v;
  }

 private:
  std::mt19937_64 engine_;
};

// A random orthogonal Q (Householder QR of a random matrix) times eigenvalues
// log-spaced from 1 down to 1 / condition; then scaled to unit diagonal and by
// 10^U(-6, 6) per parameter when badly_scaled (units that differ by up to 1e12).
ParamMatrix RandomPositiveDefinite(Uniform& uniform, double condition,
                                   bool badly_scaled) {
  ParamMatrix g;
  for (int c = 0; c < kN; ++c) g.col(c) = uniform.Vector();
  const ParamMatrix q = Eigen::HouseholderQR<ParamMatrix>(g).householderQ();
  ParamVector eigenvalues;
  for (int i = 0; i < kN; ++i) eigenvalues[i] = std::pow(condition, -i / (kN - 1.0));
  const ParamMatrix s0 = q * eigenvalues.asDiagonal() * q.transpose();
  ParamVector e = s0.diagonal().cwiseSqrt().cwiseInverse();
  if (badly_scaled) {
    for (int i = 0; i < kN; ++i) e[i] *= std::pow(10.0, 6.0 * uniform());
  }
  const ParamMatrix n = e.asDiagonal() * s0 * e.asDiagonal();
  return 0.5 * (n + n.transpose());
}

// The unit-diagonal scaling of N, S = D N D, D = diag(N_jj)^-1/2 (as the solver
// forms it).
ParamVector ScalingOf(const ParamMatrix& N) {
  return N.diagonal().cwiseSqrt().cwiseInverse();
}

// Tolerance of the comparison with Eigen's LDLT, relative, in the scaled unknowns
// y = D^-1 x. Each solver is backward stable: the computed y solves (S + dS) y = Db
// with |dS| <= gamma_{3n+1} |R^T| |R| entrywise [Higham2002, Thm 10.4] (the mpcal
// solver's LDL^T is that Cholesky factor without square roots, R = D^1/2 L^T, and
// |L| |D| |L^T| = |R^T| |R|), and with
// unit diagonal |R^T| |R| has entries <= 1 (Cauchy-Schwarz), so ||dS||_2 <= n
// gamma_{3n+1}. Forming S = D N D and undoing it adds <= 6 u per entry, hence
// n gamma_{3n+7}. Forward error <= ||S^-1||_2 ||dS||_2 per solver; two solvers.
double LdltTolerance(double lambda_min) {
  return 2.0 * kN * Gamma(3 * kN + 7) / lambda_min;
}

double LambdaMin(const ParamMatrix& S) {
  return Eigen::SelfAdjointEigenSolver<ParamMatrix>(S, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

double RelativeError(const ParamVector& x, const ParamVector& reference) {
  return (x - reference).norm() / reference.norm();
}

// Against Eigen's LDLT on 60 random SPD matrices: condition 1 to 1e10, well and badly
// scaled; solution and inverse within LdltTolerance (~1e-4 at condition 1e10, where
// errors of ~2e-7 are seen) in the scaled unknowns, and the smallest pivot between
// lambda_min(S) and 1, since each pivot 1 - R_j^2 is a Schur complement of S (minus n
// gamma rounding of S).
TEST(SolveNormalEquations, AgreesWithLdltOnRandomPositiveDefiniteMatrices) {
  Uniform uniform(20240611);
  for (const bool badly_scaled : {false, true}) {
    for (const double condition : {1.0, 1e2, 1e4, 1e6, 1e8, 1e10}) {
      for (int trial = 0; trial < 5; ++trial) {
        const ParamMatrix N = RandomPositiveDefinite(uniform, condition, badly_scaled);
        const ParamVector rhs = uniform.Vector();
        const ParamVector d = ScalingOf(N);
        const ParamMatrix S = d.asDiagonal() * N * d.asDiagonal();
        const double lambda_min = LambdaMin(S);
        const double tol = LdltTolerance(lambda_min);
        const NormalSolution n = SolveNormalEquations(N, rhs);
        ASSERT_FALSE(n.singular) << "condition " << condition;
        const Eigen::LDLT<ParamMatrix> ldlt(N);
        const ParamVector x = ldlt.solve(rhs);
        const ParamMatrix inverse = ldlt.solve(ParamMatrix::Identity());
        EXPECT_LE(RelativeError(n.solution.cwiseQuotient(d), x.cwiseQuotient(d)), tol)
            << "condition " << condition << " badly_scaled " << badly_scaled;
        for (int c = 0; c < kN; ++c) {  // D^-1 N^-1 e_c: column c of S^-1 D^-1
          EXPECT_LE(RelativeError(n.Inverse().col(c).cwiseQuotient(d),
                                  inverse.col(c).cwiseQuotient(d)),
                    tol)
              << "column " << c << " condition " << condition;
        }
        EXPECT_GE(n.min_pivot, lambda_min - kN * Gamma(3 * kN + 7));
        EXPECT_LE(n.min_pivot, 1.0 + kN * Gamma(3 * kN + 7));
      }
    }
  }
}

// Powers of two change units without rounding: D' = D / E and D' N' D' = D N D
// exactly, so the pivots are the same bits and the solution is x / E exactly.
TEST(SolveNormalEquations, ChangeOfUnitsByPowersOfTwoIsExact) {
  Uniform uniform(7);
  const ParamMatrix N = RandomPositiveDefinite(uniform, 1e6, /*badly_scaled=*/false);
  const ParamVector rhs = uniform.Vector();
  ParamVector e;
  for (int i = 0; i < kN; ++i) e[i] = std::ldexp(1.0, 10 * (i - 4));  // 2^-40 .. 2^40
  const ParamMatrix N_scaled = e.asDiagonal() * N * e.asDiagonal();
  const NormalSolution a = SolveNormalEquations(N, rhs);
  const NormalSolution b = SolveNormalEquations(N_scaled, e.cwiseProduct(rhs));
  ASSERT_FALSE(a.singular);
  ASSERT_FALSE(b.singular);
  EXPECT_EQ(a.min_pivot, b.min_pivot);
  for (int i = 0; i < kN; ++i) EXPECT_EQ(b.solution[i], a.solution[i] / e[i]) << i;
}

// Only the lower triangle is read: NaN and huge values above the diagonal leave
// every bit of the result unchanged.
TEST(SolveNormalEquations, ReadsOnlyTheLowerTriangle) {
  Uniform uniform(11);
  const ParamMatrix N = RandomPositiveDefinite(uniform, 1e3, /*badly_scaled=*/true);
  const ParamVector rhs = uniform.Vector();
  ParamMatrix garbage = N;
  for (int j = 1; j < kN; ++j) {
    for (int i = 0; i < j; ++i) garbage(i, j) = (i + j) % 2 == 0 ? kNaN : 1e300;
  }
  const NormalSolution clean = SolveNormalEquations(N, rhs);
  const NormalSolution dirty = SolveNormalEquations(garbage, rhs);
  ASSERT_FALSE(dirty.singular);
  EXPECT_EQ(dirty.min_pivot, clean.min_pivot);
  EXPECT_EQ(dirty.solution, clean.solution);
  EXPECT_EQ(dirty.Inverse(), clean.Inverse());
}

// The variances are the inverse's diagonal to the bit (the same products in the same
// order), on random SPD matrices of condition 1 to 1e10, well and badly scaled.
TEST(SolveNormalEquations, VariancesAreTheInversesDiagonalBitForBit) {
  Uniform uniform(31);
  for (const bool badly_scaled : {false, true}) {
    for (const double condition : {1.0, 1e3, 1e6, 1e10}) {
      for (int trial = 0; trial < 5; ++trial) {
        const NormalSolution n = SolveNormalEquations(
            RandomPositiveDefinite(uniform, condition, badly_scaled), uniform.Vector());
        ASSERT_FALSE(n.singular) << "condition " << condition;
        const ParamVector variances = n.Variances();
        const ParamMatrix inverse = n.Inverse();
        for (int i = 0; i < kN; ++i) {
          EXPECT_EQ(std::bit_cast<std::uint64_t>(variances[i]),
                    std::bit_cast<std::uint64_t>(inverse(i, i)))
              << "entry " << i << ", condition " << condition << ", badly_scaled "
              << badly_scaled;
        }
      }
    }
  }
}

void ExpectSingular(const ParamMatrix& N, const ParamVector& rhs, const char* what) {
  const NormalSolution n = SolveNormalEquations(N, rhs);
  EXPECT_TRUE(n.singular) << what << ", min_pivot " << n.min_pivot;
  EXPECT_LT(n.min_pivot, kMinPivot) << what;
  EXPECT_EQ(n.solution, ParamVector::Zero()) << what;
  EXPECT_EQ(n.Inverse(), ParamMatrix::Zero()) << what;
  EXPECT_EQ(n.Variances(), ParamVector::Zero()) << what;
}

// A 20 x 9 random design's A^T A, badly scaled columns.
ParamMatrix RandomGram(Uniform& uniform, Eigen::Matrix<double, 20, kN>& a) {
  for (int r = 0; r < a.rows(); ++r) a.row(r) = uniform.Vector().transpose();
  for (int c = 0; c < kN; ++c) a.col(c) *= std::pow(10.0, 3.0 * uniform());
  return a.transpose() * a;
}

// Exact rank loss: a parameter with no information (a zero row and column), two
// parameters with the same column of the design, a rank-8 product B B^T. The
// scaled pivot of a dependent column is rounding, ~n u ~ 1e-15, far below 1e-12.
TEST(SolveNormalEquations, ExactRankLossIsSingular) {
  Uniform uniform(17);
  const ParamVector rhs = uniform.Vector();
  Eigen::Matrix<double, 20, kN> a;
  ParamMatrix N = RandomGram(uniform, a);
  ASSERT_FALSE(SolveNormalEquations(N, rhs).singular);  // before the damage
  N.row(4).setZero();
  N.col(4).setZero();
  ExpectSingular(N, rhs, "zero column");

  RandomGram(uniform, a);
  a.col(7) = a.col(2);
  ExpectSingular(a.transpose() * a, rhs, "two equal columns");
  a.col(7) = -1e3 * a.col(2);  // proportional, in other units
  ExpectSingular(a.transpose() * a, rhs, "proportional columns");

  Eigen::Matrix<double, kN, kN - 1> b;
  for (int c = 0; c < kN - 1; ++c) b.col(c) = uniform.Vector();
  ExpectSingular(b * b.transpose(), rhs, "rank-8 product");
}

// S = identity but S(5, 2) = rho: the pivot of parameter 5 is exactly 1 - rho^2 and
// every later pivot is 1, so this also checks that the smallest pivot decides.
// rho = sqrt(1 - p) rounds rho^2 to within 1.5 u of 1 - p, and 1 - rho^2 is then
// exact: the pivot is p +- 4e-16. With units 10^U(-6, 6) the entries of D N D are
// off by <= 6 u relative, which moves the pivot by <= 2e-15. Pivots 1.01e-12 and
// 0.99e-12 are 1e-14 from kMinPivot, far beyond both.
ParamMatrix CorrelatedPair(double pivot, Uniform& uniform) {
  ParamMatrix S = ParamMatrix::Identity();
  S(5, 2) = S(2, 5) = std::sqrt(1.0 - pivot);
  ParamVector e;
  for (int i = 0; i < kN; ++i) e[i] = std::pow(10.0, 6.0 * uniform());
  return e.asDiagonal() * S * e.asDiagonal();
}

TEST(SolveNormalEquations, RankTestThresholdIsKMinPivotInAnyUnits) {
  Uniform uniform(19);
  const ParamVector rhs = uniform.Vector();
  const NormalSolution above =
      SolveNormalEquations(CorrelatedPair(1.01 * kMinPivot, uniform), rhs);
  EXPECT_FALSE(above.singular);
  EXPECT_NEAR(above.min_pivot, 1.01 * kMinPivot, 3e-15);
  EXPECT_TRUE(above.solution.allFinite());
  const NormalSolution below =
      SolveNormalEquations(CorrelatedPair(0.99 * kMinPivot, uniform), rhs);
  EXPECT_TRUE(below.singular);
  EXPECT_NEAR(below.min_pivot, 0.99 * kMinPivot, 3e-15);
}

TEST(SolveNormalEquations, NonFiniteOrNonPositiveDiagonalIsSingular) {
  Uniform uniform(23);
  const ParamMatrix N = RandomPositiveDefinite(uniform, 10.0, /*badly_scaled=*/false);
  const ParamVector rhs = uniform.Vector();
  ASSERT_FALSE(SolveNormalEquations(N, rhs).singular);
  for (const double bad : {kNaN, kInf, -kInf}) {
    ParamMatrix off = N;
    off(6, 1) = bad;
    ExpectSingular(off, rhs, "non-finite below the diagonal");
    ParamMatrix diagonal = N;
    diagonal(3, 3) = bad;
    ExpectSingular(diagonal, rhs, "non-finite diagonal");
    ParamVector bad_rhs = rhs;
    bad_rhs[8] = bad;
    ExpectSingular(N, bad_rhs, "non-finite right-hand side");
  }
  for (const double diagonal_entry : {0.0, -1.0, -0.0}) {
    ParamMatrix diagonal = N;
    diagonal(0, 0) = diagonal_entry;
    ExpectSingular(diagonal, rhs, "non-positive diagonal");
  }
}

// Every entry of the lower triangle and of rhs is checked, not only some: a NaN or an
// infinity at each position in turn makes the matrix singular (the check keeps one
// probe per row, so each row and column is tried).
TEST(SolveNormalEquations, NonFiniteAnywhereInTheLowerTriangleIsSingular) {
  Uniform uniform(29);
  const ParamMatrix N = RandomPositiveDefinite(uniform, 10.0, /*badly_scaled=*/false);
  const ParamVector rhs = uniform.Vector();
  for (const double bad : {kNaN, kInf, -kInf}) {
    for (int j = 0; j < kN; ++j) {
      for (int i = j; i < kN; ++i) {
        ParamMatrix off = N;
        off(i, j) = bad;
        EXPECT_TRUE(SolveNormalEquations(off, rhs).singular) << i << ", " << j;
      }
      ParamVector bad_rhs = rhs;
      bad_rhs[j] = bad;
      EXPECT_TRUE(SolveNormalEquations(N, bad_rhs).singular) << "rhs " << j;
    }
  }
}

// AccumulateSparseRow against w a^T a and w a^T y formed explicitly, over 30 dense
// rows (all nine parameters) and 30 rows on four parameters listed out of order, of
// mixed scale, onto a starting matrix: each entry is a sum of at most 61 terms, each
// product rounded twice, so it is within gamma_63 of the sum of the terms'
// magnitudes [Higham2002, Sec. 3.1]; the explicit sum has the same bound, hence
// 2 gamma_63. The upper triangle is never touched.
TEST(AccumulateSparseRow, AddsTheWeightedOuterProductToTheLowerTriangle) {
  Uniform uniform(29);
  constexpr double kUpperSentinel = -12345.0;
  ParamMatrix N = ParamMatrix::Identity(), expected = N, magnitude = N;
  for (int j = 1; j < kN; ++j) {
    for (int i = 0; i < j; ++i) N(i, j) = kUpperSentinel;
  }
  ParamVector rhs = ParamVector::Constant(0.5), expected_rhs = rhs;
  ParamVector rhs_magnitude = rhs;
  const auto add_expected = [&](const ParamRow& a, double y, double w) {
    expected += w * a.transpose() * a;
    magnitude += w * a.cwiseAbs().transpose() * a.cwiseAbs();
    expected_rhs += w * y * a.transpose();
    rhs_magnitude += std::abs(w * y) * a.cwiseAbs().transpose();
  };
  for (int r = 0; r < 30; ++r) {
    const ParamRow a = uniform.Vector().transpose() * std::pow(10.0, 3.0 * uniform());
    const double y = uniform(), w = std::pow(10.0, 2.0 * uniform());
    std::array<int, kN> index;
    std::array<double, kN> values;
    for (int j = 0; j < kN; ++j) index[j] = j, values[j] = a[j];
    AccumulateSparseRow<kN>(index, values, y, w, N, rhs);
    add_expected(a, y, w);
  }
  const std::array<int, 4> sparse = {kThetaZx, kSfZ, kThetaZy, kBiasZ};
  for (int r = 0; r < 30; ++r) {
    std::array<double, 4> values;
    ParamRow a = ParamRow::Zero();
    for (int k = 0; k < 4; ++k) a[sparse[k]] = values[k] = uniform();
    const double y = uniform(), w = std::pow(10.0, 2.0 * uniform());
    AccumulateSparseRow<4>(sparse, values, y, w, N, rhs);
    add_expected(a, y, w);
  }
  for (int j = 0; j < kN; ++j) {
    for (int i = 0; i < kN; ++i) {
      if (i < j) {
        EXPECT_EQ(N(i, j), kUpperSentinel) << i << "," << j;
      } else {
        EXPECT_NEAR(N(i, j), expected(i, j), 2.0 * Gamma(63) * magnitude(i, j))
            << i << "," << j;
      }
    }
    EXPECT_NEAR(rhs[j], expected_rhs[j], 2.0 * Gamma(63) * rhs_magnitude[j]) << j;
  }
}

}  // namespace
}  // namespace mpcal::estimators::testing
