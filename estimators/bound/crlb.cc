// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/bound/crlb.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/internal/design_checks.h"
#include "estimators/internal/norm_positions.h"
#include "estimators/internal/param_subset.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Roundings in one position's term of the information, at most, along its longest
// chain (NormPositions::Information): T^-1 by forward substitution (5 per entry),
// x = K u (1), B = 2 x^T T^-1 (5), an entry of A = -B ForwardJacobian(x) (1), |B|^2
// and M = s^2 |B|^2 (6), the weight 1 / M and the product of two entries (3).
constexpr double kTermRoundings = 24.0;

// --- Information, one position at a time: O(n) time, O(1) memory ------------------

// H^T H / s^2 of a position with known direction u [Kay1993, Sec. 3.9], added to info.
void AddKnownOrientationTerm(const CalibrationModel& truth, const Eigen::Vector3d& u,
                             double K, double s2, ParamMatrix& info) {
  const ParamJacobian H = truth.ForwardJacobian(K * u);  // dl_i/dxi (4)
  info.noalias() += H.transpose() * H / s2;
}

// sum_a H_a^T C^-1 H_a (crlb.h), H_a the rows of axis a of every position's H_i:
// X = L^-1 H_a with C = L L^T, and X^T X.
ParamMatrix CorrelatedKnownOrientation(const CalibrationModel& truth,
                                       const std::vector<Eigen::Vector3d>& directions,
                                       double K, const PositionCovariance& C) {
  const auto n = static_cast<Eigen::Index>(directions.size());
  std::array<Eigen::MatrixXd, 3> H;
  H.fill(Eigen::MatrixXd(n, kNumParams));
  for (Eigen::Index i = 0; i < n; ++i) {
    const ParamJacobian Hi =
        truth.ForwardJacobian(K * directions[static_cast<std::size_t>(i)]);  // (4)
    for (int a = 0; a < 3; ++a) H[a].row(i) = Hi.row(a);
  }
  ParamMatrix info = ParamMatrix::Zero();
  for (int a = 0; a < 3; ++a) {
    const Eigen::MatrixXd X = C.factor().matrixL().solve(H[a]);
    info.noalias() += X.transpose() * X;
  }
  return info;
}

// A^T M^-1 A with M_ij = C_ij B_i B_j^T (crlb.h), A_i and B_i = -(A_i's bias
// entries) from the rows of NormRowAtInput at x_i = K u_i, the solver's formula.
ParamMatrix CorrelatedNorm(const CalibrationModel& truth, const Design& design) {
  const PositionCovariance& C = *design.covariance;
  const auto n = C.positions();
  const Eigen::Matrix3d t_inverse = truth.InverseJacobianObservation();
  Eigen::MatrixXd A(n, kNumParams), B(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const NormRow r = NormRowAtInput(
        t_inverse, design.K * design.directions[static_cast<std::size_t>(i)], 1.0);
    A.row(i) = r.a;
    B.row(i) = -r.a.segment<3>(kBiasX);
  }
  const Eigen::MatrixXd M = C.matrix().cwiseProduct(B * B.transpose());
  const Eigen::LLT<Eigen::MatrixXd> m(M);
  if (m.info() != Eigen::Success) {
    throw std::logic_error("CorrelatedNorm: B (I (x) C) B^T is not positive definite");
  }
  const Eigen::MatrixXd X = m.matrixL().solve(A);
  return X.transpose() * X;
}

ParamMatrix KnownOrientationSum(const CalibrationModel& truth, const Design& design) {
  if (design.covariance) {
    return CorrelatedKnownOrientation(truth, design.directions, design.K,
                                      *design.covariance);
  }
  ParamMatrix info = ParamMatrix::Zero();
  for (std::size_t i = 0; i < design.directions.size(); ++i) {
    AddKnownOrientationTerm(truth, design.directions[i], design.K,
                            MeanVariance(design, i), info);
  }
  return info;
}

// sum_i H_i^T n_i n_i^T H_i / (s_i^2 |n_i|^2), n_i = T^-T u_i (crlb.h): the
// Gauss-Helmert normal matrix at the truth, built by the solver's own position
// passes (NormPositions::Information) from x_i = K u_i, in chunks of kChunk
// positions so that memory stays O(1).
ParamMatrix NormSum(const CalibrationModel& truth, const Design& design) {
  if (design.covariance) return CorrelatedNorm(truth, design);
  constexpr std::size_t kChunk = 256;
  thread_local NormPositions positions;
  std::array<Eigen::Vector3d, kChunk> inputs;
  std::array<double, kChunk> variances;
  ParamMatrix info = ParamMatrix::Zero();
  const std::size_t n = design.directions.size();
  for (std::size_t first = 0; first < n; first += kChunk) {
    const std::size_t count = std::min(kChunk, n - first);
    for (std::size_t k = 0; k < count; ++k) {
      inputs[k] = design.K * design.directions[first + k];
      variances[k] = MeanVariance(design, first + k);
    }
    ParamMatrix chunk;
    positions.LoadInputs({inputs.data(), count}, {variances.data(), count});
    positions.Information(truth, chunk);
    info += chunk;
  }
  return info;
}

// +x -x +y -y +z -z for face = 0 .. 5.
Eigen::Vector3d Face(int face) {
  return (face % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(face / 2);
}

// Whether u is at the face, within the tolerance of SolveSixPosition.
bool AtFace(const Eigen::Vector3d& u, int face) {
  return (u - Face(face)).norm() <= kUnitVectorTolerance;
}

// The information and the number of the positions a method uses.
struct Information {
  ParamMatrix matrix = ParamMatrix::Zero();
  double positions = 0.0;
};

// SPM's data: every position at one of the six faces, summed face by face; nothing
// when a face is missing.
Information SixFaceInformation(const CalibrationModel& truth, const Design& design) {
  const auto& directions = design.directions;
  for (int face = 0; face < 6; ++face) {
    const auto at = [face](const Eigen::Vector3d& u) { return AtFace(u, face); };
    if (std::none_of(directions.begin(), directions.end(), at)) return {};
  }
  Information info;
  std::vector<Eigen::Index> used;
  for (int face = 0; face < 6; ++face) {
    for (std::size_t i = 0; i < directions.size(); ++i) {
      if (!AtFace(directions[i], face)) continue;
      used.push_back(static_cast<Eigen::Index>(i));
      if (!design.covariance) {
        AddKnownOrientationTerm(truth, directions[i], design.K, MeanVariance(design, i),
                                info.matrix);
      }
      info.positions += 1.0;
    }
  }
  if (design.covariance) {
    std::vector<Eigen::Vector3d> faces;
    for (const Eigen::Index i : used)
      faces.push_back(directions[static_cast<std::size_t>(i)]);
    info.matrix = CorrelatedKnownOrientation(truth, faces, design.K,
                                             design.covariance->Restricted(used));
  }
  return info;
}

std::bitset<kNumParams> EstimatedParams(Method method) {
  std::bitset<kNumParams> estimated;
  if (method == Method::kSixPosition) {
    for (int j = kSfX; j <= kBiasZ; ++j) estimated.set(j);  // th known (= 0) by SPM
  } else {
    estimated.set();
  }
  return estimated;
}

// Information of the data `method` uses at the truth, with the rows and columns of
// the parameters it does not estimate set to 0 (those are known, not nuisances).
Information MethodInformation(Method method, const CalibrationModel& truth,
                              const Design& design,
                              const std::bitset<kNumParams>& estimated) {
  Information info;
  if (method == Method::kSixPosition) {
    info = SixFaceInformation(truth, design);
  } else {
    info.matrix = method == Method::kNorm ? NormSum(truth, design)
                                          : KnownOrientationSum(truth, design);
    info.positions = static_cast<double>(design.directions.size());
  }
  for (int j = 0; j < kNumParams; ++j) {
    if (estimated[j]) continue;
    info.matrix.row(j).setZero();
    info.matrix.col(j).setZero();
  }
  return info;
}

// --- Estimability at the truth ----------------------------------------------------
//
// Write J = S M S with S = diag(K x3, 1 x3, K x3) (SF and th multiply x = K u, b
// does not): M = sum_i m_i m_i^T / s_i^2 (norm methods; H~_i^T H~_i / s_i^2 with
// known directions), with m_i dimensionless and its entries at most 1 in magnitude,
// whatever K, s_i and the units. Each m_i is made from u_i in at most
// kTermRoundings = 24 roundings.
//
// (1) Columns at the rounding level. An entry of m_i is then in error by at most
//     24 eps |m_i| absolutely, so a column with M_jj <= (2 24 eps)^2 trace M
//     (trace M = sum_i |m_i|^2 / s_i^2) is rounding noise: the information of that
//     parameter is 0 to working precision. It is not estimable, and it is left out,
//     as an exactly zero column is (which changes no other bound). A band of
//     directions 0.03 deg thick still has M_jj ~ 1e-14 trace M.
// (2) Null eigenvalues. An entry of m_i is a single product (H has one nonzero per
//     column) of components of u and of n = T^-T u, so it is accurate to a few eps
//     of itself, unless a component of n is a cancellation. Then every entry of J, a
//     sum of n products, has a rounding error <= (n + 24) eps sum_i |m_ij m_ik| <=
//     (n + 24) eps sqrt(J_jj J_kk) (Cauchy-Schwarz, with the weights 1/s_i^2)
//     [Higham2002, Sec. 3.1]. In the correlation-scaled C = D J D,
//     D = diag(J_jj)^-1/2 (unit diagonal, invariant to the units, K and the s_i),
//     every entry then moves by <= (n + 24) eps, so
//     ||dC||_2 <= ||dC||_F <= p (n + 24) eps on p parameters, and by Weyl's theorem
//     so does every eigenvalue [GolubVanLoan2013, Sec. 8.1]. An eigenvalue
//     <= tau = c (n + 24) eps lambda_max with c = 2p (that bound with a factor 2 of
//     margin; lambda_max >= 1, the largest diagonal entry) cannot be told from 0:
//     null. A column made of cancellations yet above the level of (1), from a design
//     within ~1e-12 of one that cannot see the parameter, is the case this leaves
//     to rounding.
// (3) The range. e_j is in the range of C (and of J: D is diagonal) when its part in
//     the computed null space V_0 is ||V_0^T e_j|| <= tau / lambda_r, lambda_r the
//     smallest retained eigenvalue: the exact null space has the residual dC times it
//     in the computed C, whose other eigenvalues are >= lambda_r, so by the
//     sin-theta theorem [DavisKahan1970] it is within an angle ||dC|| / lambda_r <=
//     tau / (2 lambda_r) of the computed one (a factor 2 of margin again).
// The bound of estimable j, k is then (D V_r L_r^-1 V_r^T D)_jk, a generalised
// inverse of J, which for e_j, e_k in its range is (J^+)_jk [Stoica2001].

// S of M = S^-1 J S^-1.
ParamVector InformationScale(double K) {
  ParamVector scale = ParamVector::Constant(K);
  scale.segment<3>(kBiasX).setOnes();
  return scale;
}

// (1): the estimated parameters whose information column is above rounding noise.
std::vector<int> ResolvedParams(const ParamMatrix& J,
                                const std::bitset<kNumParams>& estimated, double K) {
  const ParamVector m = J.diagonal().cwiseQuotient(InformationScale(K).cwiseAbs2());
  const std::vector<int> candidates = ParamIndices(estimated);
  double trace = 0.0;
  for (const int j : candidates) trace += m[j];
  const double noise = std::pow(2.0 * kTermRoundings * kEps, 2) * trace;
  std::vector<int> resolved;
  for (const int j : candidates) {
    if (m[j] > noise) resolved.push_back(j);
  }
  return resolved;
}

struct Estimability {
  int rank = 0;
  std::bitset<kNumParams> observable;
  ParamMatrix covariance = ParamMatrix::Zero();
};

// (2), (3) and the bound on the resolved parameters of J from `positions` terms.
Estimability Analyse(const ParamMatrix& J, const std::vector<int>& resolved,
                     double positions) {
  Estimability e;
  if (resolved.empty()) return e;
  const Eigen::MatrixXd Jr = Restrict(J, resolved);
  const Eigen::VectorXd d = Jr.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d.asDiagonal() * Jr *
                                                           d.asDiagonal());
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  const auto p = lambda.size();
  const double tau = 2.0 * static_cast<double>(p) * (positions + kTermRoundings) * kEps *
                     lambda[p - 1];  // (2)
  const auto null_count = (lambda.array() <= tau).count();
  e.rank = static_cast<int>(p - null_count);
  if (e.rank == 0) return e;
  const double range_tolerance = tau / lambda[null_count];  // (3)
  const Eigen::MatrixXd null_space = eig.eigenvectors().leftCols(null_count);
  for (Eigen::Index a = 0; a < p; ++a) {
    // Full rank: no null space, every parameter observable (a row of the empty
    // matrix would offset its null data pointer, undefined behaviour).
    if (null_count == 0 || null_space.row(a).norm() <= range_tolerance) {
      e.observable.set(resolved[a]);
    }
  }
  const Eigen::VectorXd kept = lambda.tail(e.rank);
  const Eigen::MatrixXd V = eig.eigenvectors().rightCols(e.rank);
  const Eigen::MatrixXd bound = d.asDiagonal() * V * kept.cwiseInverse().asDiagonal() *
                                V.transpose() * d.asDiagonal();
  for (Eigen::Index a = 0; a < p; ++a) {
    for (Eigen::Index b = 0; b < p; ++b) {
      if (!e.observable[resolved[a]] || !e.observable[resolved[b]]) continue;
      e.covariance(resolved[a], resolved[b]) = bound(a, b);
    }
  }
  return e;
}

// The weight of the stacked means, (I_3 (x) C)^-1 in the order (position, axis):
// W_(3i+a),(3j+b) = delta_ab (C^-1)_ij, or 1 / s_i^2 on the diagonal (white).
Eigen::MatrixXd StackedWeight(const Design& design) {
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  Eigen::MatrixXd C_inverse = Eigen::MatrixXd::Zero(n, n);
  if (design.covariance) {
    C_inverse = design.covariance->factor().solve(Eigen::MatrixXd::Identity(n, n));
  } else {
    for (Eigen::Index i = 0; i < n; ++i) {
      C_inverse(i, i) = 1.0 / MeanVariance(design, static_cast<std::size_t>(i));
    }
  }
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      W.block<3, 3>(3 * i, 3 * j).diagonal().setConstant(C_inverse(i, j));
    }
  }
  return W;
}

}  // namespace

ParamMatrix FisherKnownOrientation(const CalibrationModel& truth, const Design& design) {
  ValidateDesign(design);
  return KnownOrientationSum(truth, design);
}

ParamMatrix FisherExplicitNorm(const CalibrationModel& truth, const Design& design) {
  ValidateDesign(design);
  const Eigen::Matrix3d T = truth.T();
  const auto n = static_cast<Eigen::Index>(design.directions.size());
  // The Jacobian of the stacked means by (xi, a_1, c_1, ..., a_n, c_n); position i
  // has the rows [H_i  0 .. G_i .. 0] with G_i = dl_i/d(a_i, c_i) at 0.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * n, kNumParams + 2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d& u = design.directions[static_cast<std::size_t>(i)];
    D.block<3, kNumParams>(3 * i, 0) = truth.ForwardJacobian(design.K * u);  // (4)
    // d normalize(u + a e1 + c e2)/d(a, c) at 0 = (I - u u^T)[e1 e2] = [e1 e2], so
    // G_i = K T [e1 e2].
    D.block<3, 2>(3 * i, kNumParams + 2 * i) = design.K * T * PerpendicularBasis(u);
  }
  const Eigen::MatrixXd J = D.transpose() * StackedWeight(design) * D;  // [Kay1993]
  // Information of xi with the nuisances unknown: the Schur complement
  //   J_xx - J_xn J_nn^-1 J_nx  [Kay1993, Sec. 3.7: (J^-1)_xx = (J_xx - ..)^-1].
  // J_nn is positive definite for K > 0, T regular and W positive definite.
  const Eigen::LLT<Eigen::MatrixXd> nuisance(J.bottomRightCorner(2 * n, 2 * n));
  if (nuisance.info() != Eigen::Success) {
    throw std::logic_error(
        "FisherExplicitNorm: nuisance information not positive definite");
  }
  const ParamMatrix schur = J.topLeftCorner<kNumParams, kNumParams>() -
                            J.topRightCorner(kNumParams, 2 * n) *
                                nuisance.solve(J.bottomLeftCorner(2 * n, kNumParams));
  return 0.5 * (schur + schur.transpose());  // symmetric up to rounding: make it exact
}

ParamMatrix FisherGaussHelmertNorm(const CalibrationModel& truth, const Design& design) {
  ValidateDesign(design);
  return NormSum(truth, design);
}

Crlb ComputeCrlb(Method method, const CalibrationModel& truth, const Design& design) {
  ValidateDesign(design);
  Crlb crlb;
  crlb.estimated = EstimatedParams(method);
  const Information info = MethodInformation(method, truth, design, crlb.estimated);
  const Estimability e = Analyse(
      info.matrix, ResolvedParams(info.matrix, crlb.estimated, design.K), info.positions);
  crlb.fisher = info.matrix;
  crlb.covariance = e.covariance;
  crlb.std = crlb.covariance.diagonal().cwiseSqrt();
  crlb.observable = e.observable;
  crlb.rank = e.rank;
  return crlb;
}

}  // namespace mpcal::estimators
